// The box [-1.5,1.5]x[-1.5,1.5]x[-0.75,0.75] minus the solid torus centred at
// the origin, axis z, major radius 1.0, minor radius 0.3.
// Regenerate data/torus-in-box.mesh with data/gmsh/make.sh.
// Boundary patches (Medit triangle refs):
//   1: x = -1.5   2: x = +1.5   3: y = -1.5   4: y = +1.5   5: z = -0.75   6: z = +0.75
//   7: the torus (sqrt(x^2 + y^2) - 1)^2 + z^2 = 0.3^2
// Subdomain ref 1.
SetFactory("OpenCASCADE");
Mesh.Algorithm = 6;          // Frontal-Delaunay on the surfaces
Mesh.Algorithm3D = 1;        // Delaunay
Mesh.MeshSizeFromCurvature = 0;
Mesh.MeshSizeMin = 0.15;
Mesh.MeshSizeMax = 0.3;

Box(1) = {-1.5, -1.5, -0.75, 3, 3, 1.5};
Torus(2) = {0, 0, 0, 1.0, 0.3};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };

eps = 1e-6;
Physical Surface(1) = Surface In BoundingBox{-1.5-eps, -1.5-eps, -0.75-eps, -1.5+eps, 1.5+eps, 0.75+eps};
Physical Surface(2) = Surface In BoundingBox{ 1.5-eps, -1.5-eps, -0.75-eps,  1.5+eps, 1.5+eps, 0.75+eps};
Physical Surface(3) = Surface In BoundingBox{-1.5-eps, -1.5-eps, -0.75-eps, 1.5+eps, -1.5+eps, 0.75+eps};
Physical Surface(4) = Surface In BoundingBox{-1.5-eps,  1.5-eps, -0.75-eps, 1.5+eps,  1.5+eps, 0.75+eps};
Physical Surface(5) = Surface In BoundingBox{-1.5-eps, -1.5-eps, -0.75-eps, 1.5+eps, 1.5+eps, -0.75+eps};
Physical Surface(6) = Surface In BoundingBox{-1.5-eps, -1.5-eps,  0.75-eps, 1.5+eps, 1.5+eps,  0.75+eps};
// (a loose box: OpenCASCADE bounding boxes of curved surfaces are not tight)
torus() = Surface In BoundingBox{-1.45, -1.45, -0.6, 1.45, 1.45, 0.6};
Physical Surface(7) = {torus()};
Physical Volume(1) = {3};

// Finer on the torus (0.15) than in the box (0.3).
Field[1] = Distance;
Field[1].SurfacesList = {torus()};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = 0.15;
Field[2].SizeMax = 0.3;
Field[2].DistMin = 0.0;
Field[2].DistMax = 0.5;
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
