perimeters: two
