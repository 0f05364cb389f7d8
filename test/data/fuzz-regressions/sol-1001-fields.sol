MeshVersionFormatted 2
Dimension 3
SolAtVertices
1
1001 1
1
End
