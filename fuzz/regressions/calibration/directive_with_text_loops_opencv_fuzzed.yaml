%YAML:1.0image]height_2: _%YAML:1.0
   cols: 1
 - - - -0: 640
image_he_