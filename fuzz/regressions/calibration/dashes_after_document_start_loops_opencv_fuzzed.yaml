%YAML:1.0
--- -  - -  -- - - - -%Y AML:1.0
--$
--rows - !! ro: w- - - - - - - - - - - ight_1: 480
image_width_2: 640
image_height_2: 480
 3
   cols: 3
   dt: d
   data: [ encv-matrix
v-matrax
 -