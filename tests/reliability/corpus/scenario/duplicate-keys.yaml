name: a
name: b
controller: open_loop
controller: formation
