name: &n [*n]
controller: open_loop
