max_facets: 1000
max_file_size_mb: 1
perimeters: 3
