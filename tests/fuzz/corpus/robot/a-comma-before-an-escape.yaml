,name: "a\[31m"
c\1e-320
co standard
