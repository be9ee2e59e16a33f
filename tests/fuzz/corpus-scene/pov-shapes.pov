camera { location <0, 2, -8> look_at <0, 0, 0> }
light_source { <5, 10, -5> color rgb <1, 1, 1> }
sphere { <1, 2, 3>, 0.5 pigment { color rgb <0.9, 0.2, 0.2> } finish { phong 0.8 phong_size 60 } }
plane { <0, 1, 0>, -1 }
box { <1, 1, 1>, <-1, 0, 2> rotate <10, 20, 30> translate <1, 0, 0> }
cylinder { <0, 0, 0>, <0, 2, 0>, 0.3 open }
cone { <0, 0, 0>, 1, <0, 1, 0>, 0 }
torus { 2, 0.25 scale 2 }
disc { <0, 0, 0>, <0, 0, 1>, 1, 0.5 }
polygon { 5, <0, 0>, <1, 0>, <1, 1>, <0, 1>, <0, 0> }
difference { box { <-1, -1, -1>, <1, 1, 1> } sphere { <0, 1, 0>, 0.9 } }
