MeshVersionFormatted 2
Dimension 3
SolAtVertices
3
1 3
1 1 0 1 0 0 1
2 4 0 4 0 0 