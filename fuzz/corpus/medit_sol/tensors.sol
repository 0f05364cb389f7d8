MeshVersionFormatted 2
Dimension 3
SolAtVertices
2
3 1 2 3
1 2 3 4 0 0 0 1 0 0 0 1
5 6 7 8 0 0 0 1 0 0 0 1
End
