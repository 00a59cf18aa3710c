// Gives every core library at least one source, so a folder can start empty.
