// Golden render (tests/data/golden.json, render-csg.png): CSG difference, a rotated torus, a
// reflective floor, Phong highlight and a shadow, in the POV-Ray subset (docs/raytracer-pov-subset.md).
#version 3.7;
camera { location <0, 2, -6> look_at <0, 0.5, 0> angle 50 }
light_source { <5, 10, -5> color rgb 1 }
plane { y, -1 pigment { color rgb <0.8, 0.8, 0.8> } finish { reflection 0.2 } }
difference {
  sphere { <0, 0.5, 0>, 1 }
  cylinder { <0, 0.5, -2>, <0, 0.5, 2>, 0.4 }
  pigment { color rgb <1, 0.2, 0.2> }
  finish { phong 0.8 }
}
torus { 1.5, 0.2 rotate <20, 0, 0> pigment { color rgb <0.2, 0.4, 1> } }
