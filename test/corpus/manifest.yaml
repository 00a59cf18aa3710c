# The bad-input corpus: what the CLI (test/pipeline/corpus_test.cpp) and /slice
# (test/ros/corpus_test.py) must answer to each broken, hostile or absurd input.
#
# Fields of a case:
#   name         unique, used as the test's name and the output file's name
#   mesh         file written by make_corpus.py (default cube20.stl, a good 20 mm cube)
#   mesh_path    (/slice only) the request's mesh_path as given, instead of a corpus file
#   set          options, as --set KEY=VALUE for the CLI and 'KEY: VALUE' lines of options_yaml
#   yaml         options as raw YAML text: options_yaml for /slice, a profile file for the CLI
#   profile      profile name or path as given (a bare corpus file name means that file)
#   gcode_path   (/slice only) the requested G-code path; {outside} is a folder outside
#                ~output_dir and {escape_link} a symlink in ~output_dir pointing there
#   only         cli | ros, when the case means nothing to the other
#   skip_as_root true when root ignores what the case tests (file permissions)
#   expect       error (CLI exit 1; /slice success false) or success (exit 0, G-code written)
#   words        what the message must contain: the input it names and the problem
#   why          what the case guards against
#
# After every case /slice must still slice a good request (the node keeps serving), and a
# refused case must leave no G-code and no .part file behind.

# --- Numbers that are not numbers ---
- name: nan_binary
  mesh: nan_binary.stl
  expect: error
  words: [nan_binary.stl, "facet #4", NaN]
  why: a NaN corner poisons every comparison of slicing; it must be refused, not sliced
- name: inf_binary
  mesh: inf_binary.stl
  expect: error
  words: [inf_binary.stl, "facet #6", infinite]
  why: an infinite corner gives infinite bounds and a placement of inf - inf = NaN
- name: nan_normal
  mesh: nan_normal.stl
  expect: error
  words: [nan_normal.stl, NaN]
  why: a NaN normal marks a file written by a broken exporter
- name: nan_ascii
  mesh: nan_ascii.stl
  expect: error
  words: [nan_ascii.stl, NaN]
  why: from_chars reads the text 'nan' as a number; the finite check must still catch it
- name: overflow_ascii
  mesh: overflow_ascii.stl
  expect: error
  words: [overflow_ascii.stl, infinite]
  why: 1e999 overflows a float; it must count as infinite, not as a syntax error or garbage
- name: huge_coordinates
  mesh: huge_coordinates.stl
  expect: error
  words: [huge_coordinates.stl, outside the bed, bed_size_mm]
  why: a 1e30 mm part must be refused before slicing converts it to integer micrometres
- name: float_max_coordinates
  mesh: float_max_coordinates.stl
  expect: error
  words: [float_max_coordinates.stl, outside the bed]
  why: coordinates near FLT_MAX overflow to inf in any sum; the bed check must still hold
- name: far_away_part
  mesh: far_away_part.stl
  expect: success
  words: []
  why: a good part 10 km from the origin is centred on the bed (center_on_bed), not refused

# --- Counts that lie, files that end early ---
- name: count_4_billion
  mesh: count_4_billion.stl
  expect: error
  words: [count_4_billion.stl, "4000000000 facets", "134 bytes"]
  why: a tiny file claiming 4 billion facets must be refused before 200 GB are allocated
- name: count_max_uint32
  mesh: count_max_uint32.stl
  expect: error
  words: [count_max_uint32.stl, "4294967295 facets"]
  why: the largest count must not overflow the size computation into a small number
- name: count_too_high
  mesh: count_too_high.stl
  expect: error
  words: [count_too_high.stl, truncated, "3 facets"]
  why: a header that announces more facets than the file holds means the file was cut
- name: count_too_low
  mesh: count_too_low.stl
  expect: error
  words: [count_too_low.stl, disagrees, "134 bytes"]
  why: trailing bytes after the announced facets are not silently ignored
- name: truncated_header
  mesh: truncated_header.stl
  expect: error
  words: [truncated_header.stl, 84-byte header]
  why: a file shorter than the binary header must not be read past its end
- name: truncated_binary
  mesh: truncated_binary.stl
  expect: error
  words: [truncated_binary.stl, truncated, "12 facets"]
  why: a download cut 7 bytes short is truncated, and says by how much
- name: truncated_ascii
  mesh: truncated_ascii.stl
  expect: error
  words: [truncated_ascii.stl, "line 12", the end of the file]
  why: an ASCII file that stops mid-facet names the line where it stops
- name: zero_facets_binary
  mesh: zero_facets_binary.stl
  expect: error
  words: [zero_facets_binary.stl, no facets]
  why: a valid header with no facet is no part
- name: zero_facets_ascii
  mesh: zero_facets_ascii.stl
  expect: error
  words: [zero_facets_ascii.stl, no facets]
  why: "'solid ... endsolid' with nothing between is no part"
- name: empty_file
  mesh: empty.stl
  expect: error
  words: [empty.stl, empty]
  why: a zero-byte file (a failed export) is named as empty
- name: whitespace_only
  mesh: whitespace_only.stl
  expect: error
  words: [whitespace_only.stl, 84-byte header]
  why: blank text is neither ASCII STL (no 'solid') nor a binary STL

# --- Text and noise that are not STL ---
- name: ascii_garbage
  mesh: ascii_garbage.stl
  expect: error
  words: [ascii_garbage.stl, "line 3", "'lop'"]
  why: a misspelt keyword is shown with its line
- name: ascii_bad_number
  mesh: ascii_bad_number.stl
  expect: error
  words: [ascii_bad_number.stl, expected a number, "1.2.3"]
  why: a malformed number is not read as 1.2 (from_chars stops early; the whole word must parse)
- name: ascii_no_endsolid
  mesh: ascii_no_endsolid.stl
  expect: error
  words: [ascii_no_endsolid.stl, endsolid]
  why: an ASCII file without its closing line was cut short
- name: ascii_four_vertices
  mesh: ascii_four_vertices.stl
  expect: error
  words: [ascii_four_vertices.stl, "line 7", endloop]
  why: a polygon with four corners is not an STL triangle
- name: text_not_stl
  mesh: text_not_stl.stl
  expect: error
  words: [text_not_stl.stl, not an STL]
  why: a text file read as binary gives a random facet count; say it is not an STL, not that it is too big
- name: html_page
  mesh: html_page.stl
  expect: error
  words: [html_page.stl, not an STL]
  why: a web server's error page saved as .stl (a common download mistake)
- name: binary_noise_after_solid
  mesh: binary_noise_after_solid.stl
  expect: error
  words: [binary_noise_after_solid.stl, not an STL]
  why: "'solid' followed by binary bytes is neither format"

# --- Shapes without volume or without a usable surface ---
- name: degenerate_only
  mesh: degenerate_only.stl
  expect: error
  words: [degenerate_only.stl, no usable facet, zero area]
  why: facets with repeated corners or on a line carry no surface
- name: one_triangle
  mesh: one_triangle.stl
  expect: error
  words: [one_triangle.stl, no height]
  why: a single flat triangle has no volume to print
- name: flat_square
  mesh: flat_square.stl
  expect: error
  words: [flat_square.stl, no height]
  why: a zero-volume part lying in one plane
- name: vertical_wall
  mesh: vertical_wall.stl
  expect: error
  words: [vertical_wall.stl, nothing to print]
  why: a zero-thickness wall gives open contour pieces only; a G-code of just a skirt is no answer
- name: open_box
  mesh: open_box.stl
  expect: error
  words: [open_box.stl, nothing to print, open edges]
  why: a box missing a whole side cannot be closed; say so instead of printing only a skirt
- name: missing_one_facet
  mesh: missing_one_facet.stl
  expect: success
  words: [closed]
  why: a box with one triangle missing is repaired (its contours closed) and the repair is reported
- name: tiny_part
  mesh: tiny_part.stl
  expect: error
  words: [tiny_part.stl, nothing to print]
  why: a 10 um cube vanishes at the slicer's resolution; an empty print must not pass as success
- name: thinner_than_a_layer
  mesh: thinner_than_a_layer.stl
  expect: success
  words: []
  why: a 0.05 mm plate still gives one printable layer

# --- Meshes that need a repair and still print ---
- name: inside_out
  mesh: inside_out.stl
  expect: success
  words: [inside-out]
  why: inverted normals (every facet wound inward) are turned outward and reported
- name: half_flipped
  mesh: half_flipped.stl
  expect: success
  words: [turned 1 facets]
  why: one facet wound against its neighbours is turned and reported
- name: duplicate_facets
  mesh: duplicate_facets.stl
  expect: success
  words: [removed 12 duplicate facets]
  why: every facet twice (an exporter bug) makes non-manifold edges until the copies go
- name: some_degenerate
  mesh: some_degenerate.stl
  expect: success
  words: [removed 3 degenerate facets]
  why: zero-area facets among good ones are dropped and reported
- name: wrong_normals
  mesh: wrong_normals.stl
  expect: success
  words: [recomputed]
  why: stored normals that disagree with the winding are recomputed from it
- name: self_intersecting
  mesh: self_intersecting.stl
  expect: success
  words: []
  why: two boxes passing through each other print as their union
- name: ascii_cube
  mesh: cube20_ascii.stl
  expect: success
  words: []
  why: the ASCII form of the good cube, the baseline of the ASCII cases
- name: symlink_to_cube
  mesh: link_to_cube.stl
  expect: success
  words: []
  why: a mesh path that is a symlink to a good file is read like the file

# --- Parts that do not fit the machine ---
- name: wider_than_bed
  mesh: wider_than_bed.stl
  expect: error
  words: [wider_than_bed.stl, outside the bed, bed_size_mm]
  why: a 300 mm part on a 200 mm bed
- name: taller_than_machine
  mesh: taller_than_machine.stl
  expect: error
  words: [taller_than_machine.stl, max_print_height_mm]
  why: a part taller than the machine reaches
- name: off_the_bed
  set: {center_on_bed: "false", translation_mm: "[-500, 0, 0]"}
  expect: error
  words: [cube20.stl, outside the bed]
  why: a part placed beside the bed
- name: giant_scale
  set: {scale: "1000"}
  expect: error
  words: [cube20.stl, outside the bed]
  why: a scale that makes a 20 mm cube 20 m wide
- name: scale_out_of_range
  set: {scale: "1e9"}
  expect: error
  words: [scale, out of range, "0.001..1000"]
  why: scales beyond the option's range are refused before placement
- name: scale_zero
  set: {scale: "0"}
  expect: error
  words: [scale, out of range]
  why: a zero scale would flatten the part to nothing

# --- Other formats, broken ---
- name: obj_garbage
  mesh: obj_garbage.obj
  expect: error
  words: [obj_garbage.obj, cannot be read]
  why: text that is not OBJ
- name: obj_vertices_only
  mesh: obj_vertices_only.obj
  expect: error
  words: [obj_vertices_only.obj]
  why: an OBJ with vertices and no face
- name: obj_bad_index
  mesh: obj_bad_index.obj
  expect: error
  words: [obj_bad_index.obj, index out of range]
  why: a face naming a vertex the file does not have must not read past the vertex array
- name: obj_nan
  mesh: obj_nan.obj
  expect: error
  words: [obj_nan.obj, NaN]
  why: NaN coordinates through assimp meet the same check as STL's
- name: obj_empty
  mesh: obj_empty.obj
  expect: error
  words: [obj_empty.obj, empty]
  why: a zero-byte OBJ
- name: ply_huge_count
  mesh: ply_huge_count.ply
  expect: error
  words: [ply_huge_count.ply, "4000000000", bytes]
  why: a PLY header announcing 4 billion vertices in a tiny file must be refused before assimp allocates for them
- name: ply_count_too_high
  mesh: ply_count_too_high.ply
  expect: error
  words: [ply_count_too_high.ply, "80 vertices"]
  why: a header announcing more vertices than the file holds made assimp read faces as vertices and slice nonsense
- name: ply_garbage
  mesh: ply_garbage.ply
  expect: error
  words: [ply_garbage.ply, end_header]
  why: a PLY without a readable header sent assimp into an endless loop
- name: not_a_zip_3mf
  mesh: not_a_zip.3mf
  expect: error
  words: [not_a_zip.3mf, cannot be read]
  why: a 3MF is a zip archive; a broken one is refused
- name: unknown_extension
  mesh: unknown_format.xyz
  expect: error
  words: [unknown_format.xyz, unknown extension, .stl]
  why: formats we do not read are refused with the list of those we do
- name: no_extension
  mesh: no_extension
  expect: error
  words: [no_extension, unknown extension]
  why: a file without an extension is not guessed at

# --- Paths that are not plain files ---
- name: missing_file
  mesh: missing.stl
  expect: error
  words: [missing.stl, does not exist]
  why: a typo in the path
- name: directory
  mesh: directory.stl
  expect: error
  words: [directory.stl, not a regular file]
  why: a folder named like a mesh
- name: fifo
  mesh: fifo.stl
  expect: error
  words: [fifo.stl, not a regular file]
  why: opening a named pipe would block the slicer forever
- name: dangling_symlink
  mesh: dangling_link.stl
  expect: error
  words: [dangling_link.stl, does not exist]
  why: a symlink whose target is gone
- name: symlink_to_dev_zero
  mesh: link_to_dev_zero.stl
  expect: error
  words: [link_to_dev_zero.stl, not a regular file]
  why: an endless device behind a harmless name must not be read
- name: unreadable_file
  mesh: unreadable.stl
  skip_as_root: true
  expect: error
  words: [unreadable.stl, cannot be]
  why: a file without read permission

# --- Resource limits ---
- name: max_facets_exceeded
  set: {max_facets: "5"}
  expect: error
  words: [cube20.stl, 12 facets, max_facets]
  why: the facet limit names the option that raises it
- name: max_facets_ascii
  mesh: cube20_ascii.stl
  set: {max_facets: "5"}
  expect: error
  words: [cube20_ascii.stl, max_facets]
  why: ASCII files have no count to check up front; the limit holds while reading
- name: max_facets_obj
  mesh: cube_obj.obj
  set: {max_facets: "5"}
  expect: error
  words: [cube_obj.obj, max_facets]
  why: the facet limit holds for the formats assimp reads
- name: max_facets_ply_header
  mesh: cube_ply.ply
  set: {max_facets: "5"}
  expect: error
  words: [cube_ply.ply, max_facets]
  why: the PLY header's face count is checked against the limit before assimp reads the file
- name: max_file_size_exceeded
  mesh: big_ascii.stl
  set: {max_file_size_mb: "1"}
  expect: error
  words: [big_ascii.stl, max_file_size_mb]
  why: the file size limit names the option that raises it
- name: max_layers_exceeded
  set: {max_layers: "50"}
  expect: error
  words: [cube20.stl, "100 layers", max_layers]
  why: the layer limit is checked before the layers are allocated and names the option
- name: max_slicing_time_exceeded
  mesh: wavy.stl
  set: {max_slicing_time_s: "0.001", layer_height_mm: "0.1", first_layer_height_mm: "0.1"}
  expect: error
  words: [max_slicing_time_s]
  why: a job over its time budget stops with an error naming the option
- name: max_facets_zero
  set: {max_facets: "0"}
  expect: error
  words: [max_facets, out of range]
  why: a limit of 0 facets would refuse every mesh

# --- Absurd options ---
- name: layer_height_negative
  set: {layer_height_mm: "-0.2"}
  expect: error
  words: [layer_height_mm, out of range, "0.01..2"]
  why: a negative layer height
- name: layer_height_zero
  set: {layer_height_mm: "0"}
  expect: error
  words: [layer_height_mm, out of range]
  why: a zero layer height means infinitely many layers
- name: layer_height_huge
  set: {layer_height_mm: "1e300"}
  expect: error
  words: [layer_height_mm, out of range]
  why: an absurdly thick layer
- name: layer_height_thicker_than_nozzle
  set: {layer_height_mm: "0.5"}
  expect: error
  words: [layer_height_mm, nozzle_diameter_mm]
  why: a layer the nozzle cannot lay
- name: layer_height_nan
  set: {layer_height_mm: "nan"}
  expect: error
  words: [layer_height_mm, not a number]
  why: NaN passes every '<' check; it must be caught by name
- name: layer_height_yaml_nan
  yaml: "layer_height_mm: .nan\n"
  expect: error
  words: [layer_height_mm, not a number]
  why: YAML's own NaN spelling
- name: layer_height_yaml_inf
  yaml: "layer_height_mm: .inf\n"
  expect: error
  words: [layer_height_mm, not a number]
  why: YAML's own infinity
- name: layer_height_text
  set: {layer_height_mm: "abc"}
  expect: error
  words: [layer_height_mm, not a number]
  why: a word where a number belongs
- name: nothing_to_print
  set: {perimeters: "0", infill_density_percent: "0", top_solid_layers: "0", bottom_solid_layers: "0"}
  expect: error
  words: [nothing to print]
  why: no walls, no infill and no shells print nothing
- name: no_walls_no_infill
  set: {perimeters: "0", infill_density_percent: "0"}
  expect: error
  words: [perimeters, infill_density_percent, air]
  why: shells with nothing between them put the top shells on air
- name: unknown_key
  set: {layer_heigth_mm: "0.2"}
  expect: error
  words: [layer_heigth_mm, unknown option, layer_height_mm]
  why: a misspelt key is an error (with the key meant), not a silent default
- name: perimeters_fraction
  set: {perimeters: "2.5"}
  expect: error
  words: [perimeters, whole number]
  why: a count that is not whole
- name: perimeters_overflow
  set: {perimeters: "99999999999999999999"}
  expect: error
  words: [perimeters, whole number]
  why: a number past the range of long must not wrap around to a small one
- name: rotation_nan
  set: {rotation_deg: "[nan, 0, 0]"}
  expect: error
  words: [rotation_deg, not a number]
  why: a NaN rotation would make every coordinate NaN
- name: bed_size_scalar
  set: {bed_size_mm: "5"}
  expect: error
  words: [bed_size_mm, list of 2 numbers]
  why: a scalar where a list belongs
- name: bad_enum
  set: {infill_pattern: hexagon}
  expect: error
  words: [infill_pattern, hexagon, rectilinear]
  why: an unknown pattern name lists the known ones
- name: bad_bool
  set: {nonplanar_layers: maybe}
  expect: error
  words: [nonplanar_layers, true or false]
  why: a bool that is neither
- name: yaml_syntax_error
  yaml: "layer_height_mm: [0.2\n"
  expect: error
  words: [YAML syntax error]
  why: broken YAML is named as such with its line
- name: yaml_list_not_map
  yaml: "- layer_height_mm\n- 0.2\n"
  expect: error
  words: [mapping]
  why: "a YAML list instead of 'option: value' lines"
- name: yaml_nested_value
  yaml: "layer_height_mm: {a: 1}\n"
  expect: error
  words: [layer_height_mm, not a number]
  why: a mapping where a number belongs
- name: unknown_placeholder
  yaml: "start_gcode: '{no_such_key} G28'\n"
  expect: error
  words: [start_gcode, no_such_key]
  why: a template naming no option
- name: urdf_not_urdf
  set: {printhead_urdf: /etc/hostname}
  expect: error
  words: [/etc/hostname, URDF]
  why: a printhead model that is not a URDF
- name: profile_not_yaml
  profile: /etc/passwd
  expect: error
  words: [/etc/passwd, mapping]
  why: a profile path to a system file; the error must not echo the file's contents back
- name: profile_binary
  profile: binary_profile.yaml
  expect: error
  words: [binary_profile.yaml, mapping]
  why: binary bytes as a profile; the error must not echo them
- name: profile_unknown
  profile: no_such_profile
  expect: error
  words: [no_such_profile, known profiles]
  why: an unknown profile name lists the known ones
- name: profile_dot_dot
  profile: ../../../../../../no/such/profile.yaml
  expect: error
  words: [profile.yaml, not found]
  why: a '..' path to nowhere is reported, not resolved into a crash
- name: many_layers_fine
  set: {layer_height_mm: "0.01", first_layer_height_mm: "0.01"}
  expect: success
  words: []
  why: 2000 layers of 10 um are absurd but within the limits, and print
- name: many_shells
  set: {top_solid_layers: "1000", bottom_solid_layers: "1000", perimeters: "100"}
  expect: success
  words: []
  why: more shells and walls than the part has room for fill it solid

# --- Hostile requests (/slice) ---
- name: gcode_path_absolute_outside
  only: ros
  gcode_path: /etc/corpus_x.gcode
  expect: error
  words: [/etc/corpus_x.gcode, outside, output_dir]
  why: an absolute path outside ~output_dir
- name: gcode_path_dot_dot
  only: ros
  gcode_path: ../corpus_escape.gcode
  expect: error
  words: [../corpus_escape.gcode, outside]
  why: "'..' out of ~output_dir"
- name: gcode_path_dot_dot_inside
  only: ros
  gcode_path: sub/../../corpus_escape.gcode
  expect: error
  words: [sub/../../corpus_escape.gcode, outside]
  why: "'..' hidden behind a subfolder"
- name: gcode_path_symlink_out
  only: ros
  gcode_path: "{escape_link}/corpus_escape.gcode"
  expect: error
  words: [corpus_escape.gcode, outside]
  why: a symlink inside ~output_dir that points out of it
- name: gcode_path_is_output_dir
  only: ros
  gcode_path: "."
  expect: error
  words: [outside]
  why: the folder itself is not a file name
- name: gcode_path_trailing_slash
  only: ros
  gcode_path: "sub/"
  expect: error
  words: [sub/]
  why: a folder, not a file
- name: mesh_path_unknown_package
  only: ros
  mesh_path: package://no_such_package_xyz/cube.stl
  expect: error
  words: [no_such_package_xyz, no ROS package]
  why: a package:// URI naming no package
- name: mesh_path_empty_package
  only: ros
  mesh_path: "package://"
  expect: error
  words: [package://]
  why: a package:// URI without a package
- name: stream_to_printer_without_driver
  only: ros
  stream_to_printer: true
  expect: error
  words: [stream_to_printer, printer driver, driver.launch]
  why: streaming with no printer driver listening is refused before slicing, not left waiting
- name: output_not_writable
  only: cli
  output: /no_such_folder_corpus/out.gcode
  expect: error
  words: [/no_such_folder_corpus/out.gcode, cannot write]
  why: an output folder that does not exist
