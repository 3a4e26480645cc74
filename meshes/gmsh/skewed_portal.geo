// The skewed portal of examples/decks/skewed_portal.toml as a Gmsh geometry: two 6 m
// columns 10 m apart along (cos 30°, sin 30°), the beam between their tops; 12 elements
// per column and 20 on the beam (transfinite curves). Physical groups name what the deck
// maps: the point groups "A", "B" (column bases: supports), "A_top", "B_top", and the line
// groups "columns" and "beam" (frames with their sections).
// Mesh it:  gmsh -1 -format msh41 skewed_portal.geo -o skewed_portal.msh
//      and  gmsh -1 -format msh41 -bin skewed_portal.geo -o skewed_portal_bin.msh
c = Cos(Pi / 6);
s = Sin(Pi / 6);
Point(1) = {0, 0, 0};
Point(2) = {0, 0, 6};
Point(3) = {10 * c, 10 * s, 0};
Point(4) = {10 * c, 10 * s, 6};
Line(1) = {1, 2};
Line(2) = {3, 4};
Line(3) = {2, 4};
Transfinite Curve{1, 2} = 13;
Transfinite Curve{3} = 21;
Physical Point("A") = {1};
Physical Point("A_top") = {2};
Physical Point("B") = {3};
Physical Point("B_top") = {4};
Physical Curve("columns") = {1, 2};
Physical Curve("beam") = {3};
