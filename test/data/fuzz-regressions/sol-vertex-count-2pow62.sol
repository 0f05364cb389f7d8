MeshVersionFormatted 2
Dimension 3
SolAtVertices
4611686018427387904
1 1
1
End
