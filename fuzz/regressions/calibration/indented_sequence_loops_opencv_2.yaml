%YAML:1.0
   cols: 3
:U - .0
---
YAML