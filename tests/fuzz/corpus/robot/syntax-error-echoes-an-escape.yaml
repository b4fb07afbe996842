name: "a\[31m"
convention: standard
