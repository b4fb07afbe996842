name: "a\À"
