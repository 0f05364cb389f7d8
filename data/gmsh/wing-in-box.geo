// A swept, tapered NACA 0012 half wing with a sharp trailing edge in a box,
// made with gmsh's OpenCASCADE kernel (issue 17): the CAD model has
// separate faces for the wing's upper side, lower side and tip, so the
// wing (one patch over three faces, as a gmsh physical group over several
// faces) exercises multi-face patches, and the trailing edge is a sharp
// ridge inside that patch.
// Root section chord 1 at z = 0 (on the symmetry plane, the box face z = 0),
// tip section chord 0.6 at z = 1, its leading edge 0.4 aft (sweep ~22 deg).
// Profile y = +-0.6 (0.2969 sqrt(x) - 0.1260 x - 0.3516 x^2 + 0.2843 x^3 - 0.1036 x^4)
// (closed trailing edge), 17 cosine-spaced stations per side (B-splines).
// Box [-1.5, 3] x [-1.5, 1.5] x [0, 2].
// Regenerate data/wing-in-box.mesh and data/wing-in-box.step with data/gmsh/make.sh.
// Boundary patches (Medit triangle refs): 1..6 the box faces x-, x+, y-, y+,
// z = 0 (symmetry, with the root hole), z+; 7 the wing (upper, lower, tip).
SetFactory("OpenCASCADE");
Mesh.Algorithm = 6;
Mesh.Algorithm3D = 1;
Mesh.MeshSizeFromCurvature = 0;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;

Point(1) = {0, 0, 0.0};
Point(2) = {0.00960735979838, 0.0167151358182, 0.0};
Point(3) = {0.0380602337444, 0.0315797177727, 0.0};
Point(4) = {0.0842651938487, 0.0439418463564, 0.0};
Point(5) = {0.146446609407, 0.0530826501229, 0.0};
Point(6) = {0.22221488349, 0.0584782618761, 0.0};
Point(7) = {0.308658283817, 0.0599884334813, 0.0};
Point(8) = {0.402454838992, 0.0579046977748, 0.0};
Point(9) = {0.5, 0.0528615020006, 0.0};
Point(10) = {0.597545161008, 0.0456742230023, 0.0};
Point(11) = {0.691341716183, 0.037188322093, 0.0};
Point(12) = {0.77778511651, 0.0281978320206, 0.0};
Point(13) = {0.853553390593, 0.0194384764402, 0.0};
Point(14) = {0.915734806151, 0.011613847212, 0.0};
Point(15) = {0.961939766256, 0.00539878451368, 0.0};
Point(16) = {0.990392640202, 0.00138777087287, 0.0};
Point(17) = {1, -1.66533453694e-17, 0.0};
Point(18) = {0.00960735979838, -0.0167151358182, 0.0};
Point(19) = {0.0380602337444, -0.0315797177727, 0.0};
Point(20) = {0.0842651938487, -0.0439418463564, 0.0};
Point(21) = {0.146446609407, -0.0530826501229, 0.0};
Point(22) = {0.22221488349, -0.0584782618761, 0.0};
Point(23) = {0.308658283817, -0.0599884334813, 0.0};
Point(24) = {0.402454838992, -0.0579046977748, 0.0};
Point(25) = {0.5, -0.0528615020006, 0.0};
Point(26) = {0.597545161008, -0.0456742230023, 0.0};
Point(27) = {0.691341716183, -0.037188322093, 0.0};
Point(28) = {0.77778511651, -0.0281978320206, 0.0};
Point(29) = {0.853553390593, -0.0194384764402, 0.0};
Point(30) = {0.915734806151, -0.011613847212, 0.0};
Point(31) = {0.961939766256, -0.00539878451368, 0.0};
Point(32) = {0.990392640202, -0.00138777087287, 0.0};
BSpline(1) = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17};
BSpline(2) = {1, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 17};
Wire(1) = {1, -2};
Point(33) = {0.4, 0, 1.0};
Point(34) = {0.405764415879, 0.0100290814909, 1.0};
Point(35) = {0.422836140247, 0.0189478306636, 1.0};
Point(36) = {0.450559116309, 0.0263651078138, 1.0};
Point(37) = {0.487867965644, 0.0318495900737, 1.0};
Point(38) = {0.533328930094, 0.0350869571257, 1.0};
Point(39) = {0.58519497029, 0.0359930600888, 1.0};
Point(40) = {0.641472903395, 0.0347428186649, 1.0};
Point(41) = {0.7, 0.0317169012003, 1.0};
Point(42) = {0.758527096605, 0.0274045338014, 1.0};
Point(43) = {0.81480502971, 0.0223129932558, 1.0};
Point(44) = {0.866671069906, 0.0169186992124, 1.0};
Point(45) = {0.912132034356, 0.0116630858641, 1.0};
Point(46) = {0.949440883691, 0.00696830832718, 1.0};
Point(47) = {0.977163859753, 0.00323927070821, 1.0};
Point(48) = {0.994235584121, 0.000832662523722, 1.0};
Point(49) = {1, -9.99200722163e-18, 1.0};
Point(50) = {0.405764415879, -0.0100290814909, 1.0};
Point(51) = {0.422836140247, -0.0189478306636, 1.0};
Point(52) = {0.450559116309, -0.0263651078138, 1.0};
Point(53) = {0.487867965644, -0.0318495900737, 1.0};
Point(54) = {0.533328930094, -0.0350869571257, 1.0};
Point(55) = {0.58519497029, -0.0359930600888, 1.0};
Point(56) = {0.641472903395, -0.0347428186649, 1.0};
Point(57) = {0.7, -0.0317169012003, 1.0};
Point(58) = {0.758527096605, -0.0274045338014, 1.0};
Point(59) = {0.81480502971, -0.0223129932558, 1.0};
Point(60) = {0.866671069906, -0.0169186992124, 1.0};
Point(61) = {0.912132034356, -0.0116630858641, 1.0};
Point(62) = {0.949440883691, -0.00696830832718, 1.0};
Point(63) = {0.977163859753, -0.00323927070821, 1.0};
Point(64) = {0.994235584121, -0.000832662523722, 1.0};
BSpline(3) = {33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49};
BSpline(4) = {33, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 49};
Wire(3) = {3, -4};
ThruSections(10) = {1, 3};
Box(100) = {-1.5, -1.5, 0, 4.5, 3, 2};
BooleanDifference(200) = { Volume{100}; Delete; }{ Volume{10}; Delete; };

eps = 1e-6;
Physical Surface(1) = Surface In BoundingBox{-1.5-eps, -1.5-eps, -eps, -1.5+eps, 1.5+eps, 2+eps};
Physical Surface(2) = Surface In BoundingBox{ 3-eps, -1.5-eps, -eps,  3+eps, 1.5+eps, 2+eps};
Physical Surface(3) = Surface In BoundingBox{-1.5-eps, -1.5-eps, -eps, 3+eps, -1.5+eps, 2+eps};
Physical Surface(4) = Surface In BoundingBox{-1.5-eps,  1.5-eps, -eps, 3+eps,  1.5+eps, 2+eps};
Physical Surface(5) = Surface In BoundingBox{-1.5-eps, -1.5-eps, -eps, 3+eps, 1.5+eps, eps};
Physical Surface(6) = Surface In BoundingBox{-1.5-eps, -1.5-eps, 2-eps, 3+eps, 1.5+eps, 2+eps};
body() = Surface In BoundingBox{-eps, -0.1, -eps, 1+eps, 0.1, 1+eps};
Physical Surface(7) = {body()};
Physical Volume(1) = {200};

// 0.08 on the wing, growing to 0.6 at 1.2 from it.
Field[1] = Distance;
Field[1].SurfacesList = {body()};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = 0.08;
Field[2].SizeMax = 0.6;
Field[2].DistMin = 0.0;
Field[2].DistMax = 1.2;
Background Field = 2;

