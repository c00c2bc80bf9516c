%YAML:1.0
   cols: 1
 - - - -0: 640
image_he_