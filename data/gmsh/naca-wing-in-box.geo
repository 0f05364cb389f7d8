// A NACA 0012 wing (chord 1 along x, span 1 along z, flat tip and root
// caps) in the box [-1,2] x [-1,1] x [-0.5,1.5]: the wing-like body of
// doc/boundary_layers.md. The profile: y = +-0.6 (0.2969 sqrt(x) - 0.1260 x
// - 0.3516 x^2 + 0.2843 x^3 - 0.1036 x^4), the closed-trailing-edge form, at
// 24 cosine-spaced stations per side (splines through them), so the trailing
// edge is sharp. Regenerate data/naca-wing-in-box.mesh with data/gmsh/make.sh.
// Boundary patches (Medit triangle refs):
//   1: x = -1   2: x = 2   3: y = -1   4: y = 1   5: z = -0.5   6: z = 1.5
//   7: the wing (both sides and both caps)
// Subdomain ref 1.
SetFactory("OpenCASCADE");
Mesh.Algorithm = 6;
Mesh.Algorithm3D = 1;
Mesh.MeshSizeFromCurvature = 0;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;

Point(1) = {1, -1.66533453694e-17, 0};
Point(2) = {0.995722430687, 0.000620021752274, 0};
Point(3) = {0.982962913145, 0.00244925115802, 0};
Point(4) = {0.961939766256, 0.00539878451368, 0};
Point(5) = {0.933012701892, 0.00933150850571, 0};
Point(6) = {0.896676670146, 0.0140756351244, 0};
Point(7) = {0.853553390593, 0.0194384764402, 0};
Point(8) = {0.804380714504, 0.0252171907429, 0};
Point(9) = {0.75, 0.0312043904302, 0};
Point(10) = {0.691341716183, 0.037188322093, 0};
Point(11) = {0.629409522551, 0.042949277987, 0};
Point(12) = {0.56526309611, 0.0482553884286, 0};
Point(13) = {0.5, 0.0528615020006, 0};
Point(14) = {0.43473690389, 0.0565142618354, 0};
Point(15) = {0.370590477449, 0.058964832651, 0};
Point(16) = {0.308658283817, 0.0599884334813, 0};
Point(17) = {0.25, 0.0594075, 0};
Point(18) = {0.195619285496, 0.0571135969855, 0};
Point(19) = {0.146446609407, 0.0530826501229, 0};
Point(20) = {0.103323329854, 0.0473789085637, 0};
Point(21) = {0.0669872981078, 0.040145167884, 0};
Point(22) = {0.0380602337444, 0.0315797177727, 0};
Point(23) = {0.0170370868555, 0.0219035366943, 0};
Point(24) = {0.00427756931309, 0.0113236824698, 0};
Point(25) = {0, 0, 0};
Point(26) = {0.00427756931309, -0.0113236824698, 0};
Point(27) = {0.0170370868555, -0.0219035366943, 0};
Point(28) = {0.0380602337444, -0.0315797177727, 0};
Point(29) = {0.0669872981078, -0.040145167884, 0};
Point(30) = {0.103323329854, -0.0473789085637, 0};
Point(31) = {0.146446609407, -0.0530826501229, 0};
Point(32) = {0.195619285496, -0.0571135969855, 0};
Point(33) = {0.25, -0.0594075, 0};
Point(34) = {0.308658283817, -0.0599884334813, 0};
Point(35) = {0.370590477449, -0.058964832651, 0};
Point(36) = {0.43473690389, -0.0565142618354, 0};
Point(37) = {0.5, -0.0528615020006, 0};
Point(38) = {0.56526309611, -0.0482553884286, 0};
Point(39) = {0.629409522551, -0.042949277987, 0};
Point(40) = {0.691341716183, -0.037188322093, 0};
Point(41) = {0.75, -0.0312043904302, 0};
Point(42) = {0.804380714504, -0.0252171907429, 0};
Point(43) = {0.853553390593, -0.0194384764402, 0};
Point(44) = {0.896676670146, -0.0140756351244, 0};
Point(45) = {0.933012701892, -0.00933150850571, 0};
Point(46) = {0.961939766256, -0.00539878451368, 0};
Point(47) = {0.982962913145, -0.00244925115802, 0};
Point(48) = {0.995722430687, -0.000620021752274, 0};
Spline(1) = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25};
Spline(2) = {25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 1};
Curve Loop(1) = {1, 2};
Plane Surface(1) = {1};
wing[] = Extrude {0, 0, 1} { Surface{1}; };
Box(100) = {-1, -1, -0.5, 3, 2, 2};
BooleanDifference(200) = { Volume{100}; Delete; }{ Volume{wing[1]}; Delete; };

eps = 1e-6;
Physical Surface(1) = Surface In BoundingBox{-1-eps, -1-eps, -0.5-eps, -1+eps, 1+eps, 1.5+eps};
Physical Surface(2) = Surface In BoundingBox{ 2-eps, -1-eps, -0.5-eps,  2+eps, 1+eps, 1.5+eps};
Physical Surface(3) = Surface In BoundingBox{-1-eps, -1-eps, -0.5-eps, 2+eps, -1+eps, 1.5+eps};
Physical Surface(4) = Surface In BoundingBox{-1-eps,  1-eps, -0.5-eps, 2+eps,  1+eps, 1.5+eps};
Physical Surface(5) = Surface In BoundingBox{-1-eps, -1-eps, -0.5-eps, 2+eps, 1+eps, -0.5+eps};
Physical Surface(6) = Surface In BoundingBox{-1-eps, -1-eps,  1.5-eps, 2+eps, 1+eps,  1.5+eps};
body() = Surface In BoundingBox{-eps, -0.1, -eps, 1+eps, 0.1, 1+eps};
Physical Surface(7) = {body()};
Physical Volume(1) = {200};

// 0.05 on the wing, growing to 0.35 at 0.8 from it.
Field[1] = Distance;
Field[1].SurfacesList = {body()};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = 0.05;
Field[2].SizeMax = 0.35;
Field[2].DistMin = 0.0;
Field[2].DistMax = 0.8;
Background Field = 2;
