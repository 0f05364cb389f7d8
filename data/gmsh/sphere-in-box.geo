// The box [-1,1]^3 minus the ball of radius 0.5 centred at the origin.
// Regenerate data/sphere-in-box.mesh with data/gmsh/make.sh.
// Boundary patches (Medit triangle refs):
//   1: x = -1   2: x = +1   3: y = -1   4: y = +1   5: z = -1   6: z = +1
//   7: the sphere |p| = 0.5
// Subdomain ref 1.
SetFactory("OpenCASCADE");
Mesh.Algorithm = 6;          // Frontal-Delaunay on the surfaces
Mesh.Algorithm3D = 1;        // Delaunay
Mesh.MeshSizeFromCurvature = 0;
Mesh.MeshSizeMin = 0.15;
Mesh.MeshSizeMax = 0.25;

Box(1) = {-1, -1, -1, 2, 2, 2};
Sphere(2) = {0, 0, 0, 0.5};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };

eps = 1e-6;
Physical Surface(1) = Surface In BoundingBox{-1-eps, -1-eps, -1-eps, -1+eps, 1+eps, 1+eps};
Physical Surface(2) = Surface In BoundingBox{ 1-eps, -1-eps, -1-eps,  1+eps, 1+eps, 1+eps};
Physical Surface(3) = Surface In BoundingBox{-1-eps, -1-eps, -1-eps, 1+eps, -1+eps, 1+eps};
Physical Surface(4) = Surface In BoundingBox{-1-eps,  1-eps, -1-eps, 1+eps,  1+eps, 1+eps};
Physical Surface(5) = Surface In BoundingBox{-1-eps, -1-eps, -1-eps, 1+eps, 1+eps, -1+eps};
Physical Surface(6) = Surface In BoundingBox{-1-eps, -1-eps,  1-eps, 1+eps, 1+eps,  1+eps};
sphere() = Surface In BoundingBox{-0.5-eps, -0.5-eps, -0.5-eps, 0.5+eps, 0.5+eps, 0.5+eps};
Physical Surface(7) = {sphere()};
Physical Volume(1) = {3};

// Finer on the sphere (0.15) than in the box (0.25).
Field[1] = Distance;
Field[1].SurfacesList = {sphere()};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = 0.15;
Field[2].SizeMax = 0.25;
Field[2].DistMin = 0.0;
Field[2].DistMax = 0.6;
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
