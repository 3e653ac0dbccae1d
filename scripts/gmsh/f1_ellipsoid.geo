// Exact OCC stand-in of the paper's f1: (x/0.8)^2 + (y/0.8)^2 + (z/0.4)^2 = 1,
// a unit sphere dilated by (0.8, 0.8, 0.4) (OCC turns it into an exact NURBS).
SetFactory("OpenCASCADE");
Sphere(1) = {0, 0, 0, 1};
Dilate {{0, 0, 0}, {0.8, 0.8, 0.4}} { Volume{1}; }
