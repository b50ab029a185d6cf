kind: passive
