# The real models of scripts/fetch_real_models: parts made outside this project, taken from Debian 12
# packages (see README.md beside this file). One entry a model:
#   name     unique, file-name safe: the prepared file is OUT_DIR/NAME.stl
#   kind     prusa_shape | openscad_example | mcad | assimp | step_gmsh | cgal | other
#   package  the Debian package that ships the source (installed when missing)
#   source   the file (or glob: the first match) in that package, as `dpkg -L` lists it; .gz is unpacked
#   member   optional: the file inside 'source' when that is a tar archive
#   prepare  copy (an STL) | openscad (render 'source' or the 'scad' text to STL) |
#            gmsh (gmsh -2 surface mesh of a STEP/IGES/.geo) | assimp (assimp export to STL)
#   scad     optional: an OpenSCAD text to render instead of a source (MCAD parts)
#   expect   slice | refuse (the slicer must refuse it with a clear message)
#   why      optional: what makes the model interesting
#   timeout_s optional: this entry's limit on the preparing command (settings.timeout_s otherwise)
settings:
  timeout_s: 20        # a render that takes longer is skipped (pick another model)
  max_facets: 300000   # a larger model is skipped
  scale:              # uniform: tiny parts grow, large ones fit both shipped beds (200 and 223 mm)
    tiny_below_mm: 20
    tiny_to_mm: 40
    fit_mm: 180
models:
  - name: prusa_box
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/box.stl
    prepare: copy
    expect: slice
    why: 'the smallest closed solid: 12 facets'
  - name: prusa_cone
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/cone.stl
    prepare: copy
    expect: slice
  - name: prusa_cylinder
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/cylinder.stl
    prepare: copy
    expect: slice
  - name: prusa_sphere
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/sphere.stl
    prepare: copy
    expect: slice
    why: the sphere of issue 22
  - name: prusa_torus
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/torus.stl
    prepare: copy
    expect: slice
    why: a hole through the part
  - name: prusa_pyramid
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/pyramid.stl
    prepare: copy
    expect: slice
    why: 4 facets, a tetrahedron-like pyramid
  - name: prusa_bunny
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/bunny.stl
    prepare: copy
    expect: slice
    why: a scanned shape, coarse
  - name: prusa_helper_disk
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/helper_disk.stl
    prepare: copy
    expect: slice
    why: 'a thin disk (PrusaSlicer''s brim helper): a part only a few layers high'
  - name: prusa_m3_hex_nut
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/M3_hex_nut.stl
    prepare: copy
    expect: slice
    why: 'tiny (5.5 mm): scaled up'
  - name: prusa_m3x10_screw
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/M3x10_screw.stl
    prepare: copy
    expect: slice
    why: 'a fine thread: many small facets'
  - name: prusa_pla_recycling_symbol
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/PLA_recycling_symbol.stl
    prepare: copy
    expect: slice
    why: a thin relief with small islands
  - name: prusa_petg_recycling_symbol
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/PETG_recycling_symbol.stl
    prepare: copy
    expect: slice
    why: a thin relief with small islands
  - name: prusa_other_recycling_symbol
    kind: prusa_shape
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/shapes/OTHER_recycling_symbol.stl
    prepare: copy
    expect: slice
    why: a thin relief with small islands
  - name: prusa_ultimaker2_bed
    kind: other
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/profiles/Ultimaker/ultimaker2_bed.stl
    prepare: copy
    expect: slice
    why: 'a printer bed model: wide and flat, 0.08 mm thin once scaled (less than a layer)'
  - name: prusa_mk3_bed
    kind: other
    package: prusa-slicer
    source: /usr/share/PrusaSlicer/profiles/PrusaResearch/mk3_bed.stl
    prepare: copy
    expect: slice
    why: a printer bed model with a logo relief, wide and flat
  - name: scad_csg
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Basics/CSG.scad
    prepare: openscad
    expect: slice
  - name: scad_letterblock
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Basics/LetterBlock.scad
    prepare: openscad
    expect: slice
    why: text cut into a cube
  - name: scad_linear_extrude
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Basics/linear_extrude.scad
    prepare: openscad
    expect: slice
  - name: scad_text_on_cube
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Basics/text_on_cube.scad
    prepare: openscad
    expect: slice
    why: 'raised text: small islands'
  - name: scad_offset
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Advanced/offset.scad
    prepare: openscad
    expect: slice
  - name: scad_projection
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Basics/projection.scad
    prepare: openscad
    expect: slice
    why: several separate parts
  - name: scad_example001
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example001.scad
    prepare: openscad
    expect: slice
  - name: scad_example002
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example002.scad
    prepare: openscad
    expect: slice
  - name: scad_example003
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example003.scad
    prepare: openscad
    expect: slice
  - name: scad_example004
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example004.scad
    prepare: openscad
    expect: slice
  - name: scad_example005
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example005.scad
    prepare: openscad
    expect: slice
  - name: scad_example007
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example007.scad
    prepare: openscad
    expect: slice
    why: made from a DXF beside it
  - name: scad_example008
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example008.scad
    prepare: openscad
    expect: slice
    why: made from a DXF beside it
  - name: scad_example009
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example009.scad
    prepare: openscad
    expect: slice
    why: made from a DXF beside it
  - name: scad_example011
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example011.scad
    prepare: openscad
    expect: slice
    why: a polyhedron written by hand
  - name: scad_example012
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example012.scad
    prepare: openscad
    expect: slice
    why: imports the STL beside it
  - name: scad_example013
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example013.scad
    prepare: openscad
    expect: slice
  - name: scad_example014
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example014.scad
    prepare: openscad
    expect: slice
  - name: scad_example016
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example016.scad
    prepare: openscad
    expect: slice
  - name: scad_example017
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example017.scad
    prepare: openscad
    expect: slice
    why: 'several parts that share edges: non-manifold (16 edges of four facets)'
  - name: scad_sign
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Parametric/sign.scad
    prepare: openscad
    expect: slice
    why: raised text on a plate
  - name: scad_functions
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Functions/functions.scad
    prepare: openscad
    expect: slice
    why: a plate 1.4 mm thin once scaled
  - name: scad_example012_stl
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example012.stl
    prepare: copy
    expect: slice
    why: an STL shipped beside the examples
  - name: scad_example016_stl
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Old/example016.stl
    prepare: copy
    expect: slice
    why: an STL shipped beside the examples
  - name: scad_projection_stl
    kind: openscad_example
    package: openscad
    source: /usr/share/openscad/examples/Basics/projection.stl
    prepare: copy
    expect: slice
    why: an STL shipped beside the examples
  - name: mcad_involute_gear
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      use <MCAD/involute_gears.scad>
      gear(number_of_teeth=17, circular_pitch=500, gear_thickness=6, rim_thickness=6, hub_thickness=10, bore_diameter=5, circles=0);
    expect: slice
    why: a spur gear with a hub and a bore
  - name: mcad_involute_gear_circles
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      use <MCAD/involute_gears.scad>
      gear(number_of_teeth=31, circular_pitch=400, gear_thickness=4, rim_thickness=8, hub_thickness=12, bore_diameter=6, circles=5);
    expect: slice
    why: a spur gear with a thin web and five holes
  - name: mcad_bevel_gear
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      use <MCAD/involute_gears.scad>
      bevel_gear(number_of_teeth=21, cone_distance=40, face_width=10, outside_circular_pitch=300, bore_diameter=5, gear_thickness=8);
    expect: slice
    why: 'teeth on a cone: slopes everywhere'
  - name: mcad_gear_2d
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      use <MCAD/gears.scad>
      linear_extrude(height=6) gear(number_of_teeth=24, diametral_pitch=1, pressure_angle=20);
    expect: slice
    why: MCAD's older gear module, extruded
  - name: mcad_auger
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      use <MCAD/screw.scad>
      auger(pitch=8, length=30, outside_radius=10, inner_radius=3, taper_ratio=0.25);
    expect: slice
    why: 'a screw flight: overhangs all around'
  - name: mcad_ball_groove
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      use <MCAD/screw.scad>
      ball_groove(pitch=10, length=30, diameter=12, ball_radius=2);
    expect: slice
    why: 'the helical groove body of a ball screw: a fine helix'
  - name: mcad_cap_bolt
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      include <MCAD/metric_fastners.scad>
      cap_bolt(8, 25);
    expect: slice
    why: an M8 cap screw (no thread)
  - name: mcad_nut_trap
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      include <MCAD/nuts_and_bolts.scad>
      difference() { cube([20, 20, 8]); translate([10, 10, 3]) nutHole(8); translate([10, 10, -1]) boltHole(8, length=10); }
    expect: slice
    why: a block with a hex nut trap and a bolt hole
  - name: mcad_bearing_608
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      include <MCAD/bearing.scad>
      bearing(model=608);
    expect: slice
    why: 'a 608 ball bearing: rings that touch'
  - name: mcad_lego_block
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      use <MCAD/lego_compatibility.scad>
      block(width=2, length=4, height=1);
    expect: slice
    why: 'a hollow brick: thin walls, studs'
  - name: mcad_nema17
    kind: mcad
    package: openscad-mcad
    prepare: openscad
    scad: |
      include <MCAD/stepper.scad>
      motor(Nema17, NemaMedium);
    expect: slice
    why: 'a stepper motor model: several touching parts'
  - name: assimp_stl_sphere_with_hole
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/STL/sphereWithHole.stl
    prepare: copy
    expect: slice
    why: 'open: a sphere with a hole (9 open edges), the second part of issue 22'
  - name: assimp_stl_spider_binary
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/STL/Spider_binary.stl
    prepare: copy
    expect: slice
    why: 'a spider: thin legs, open (72 edges) and non-manifold (16)'
  - name: assimp_stl_wuson
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/STL/Wuson.stl
    prepare: copy
    expect: slice
    why: a character model, open at its seams (412 open edges)
  - name: assimp_stl_3dsmax_export
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/STL/3DSMaxExport.STL
    prepare: copy
    expect: slice
    why: 'non-manifold: 16 edges shared by four facets'
  - name: assimp_stl_triangle
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/STL/triangle.stl
    prepare: copy
    expect: refuse
    why: 'one triangle: no volume at all'
  - name: assimp_obj_box
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/OBJ/box.obj
    prepare: assimp
    expect: slice
    why: quads, triangulated by assimp
  - name: assimp_obj_spider
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/OBJ/spider.obj
    prepare: assimp
    expect: slice
    why: 'the spider as OBJ with groups: open and non-manifold'
  - name: assimp_obj_concave_polygon
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/OBJ/concave_polygon.obj
    prepare: assimp
    expect: refuse
    why: 'one flat concave polygon: no volume at all'
  - name: assimp_off_cube
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/OFF/Cube.off
    prepare: assimp
    expect: slice
  - name: assimp_ply_cube_binary
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/PLY/cube_binary.ply
    prepare: assimp
    expect: slice
  - name: assimp_3mf_box
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/3MF/box.3mf
    prepare: assimp
    expect: slice
  - name: assimp_amf_test9
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/AMF/test9.amf
    prepare: assimp
    expect: slice
  - name: assimp_ms3d_twospheres
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/MS3D/twospheres.ms3d
    prepare: assimp
    expect: slice
    why: two spheres
  - name: assimp_3ds_fels
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/3DS/fels.3ds
    prepare: assimp
    expect: slice
    why: a rock
  - name: assimp_dae_duck
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/Collada/duck.dae
    prepare: assimp
    expect: slice
    why: the COLLADA duck
  - name: assimp_dae_teapots
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/Collada/teapots.DAE
    prepare: assimp
    expect: slice
    why: several teapots, open (192 edges)
  - name: assimp_x3d_keyboard
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/X3D/ComputerKeyboard.x3d
    prepare: assimp
    expect: slice
    why: 'a keyboard: many small keys'
  - name: assimp_lwo_sphere
    kind: assimp
    package: assimp-testmodels
    source: /usr/share/assimp/models/LWO/LWO2/sphere_with_gradient.lwo
    prepare: assimp
    expect: slice
  - name: gmsh_as1_tu_203
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/as1-tu-203.stp.gz
    prepare: gmsh
    expect: slice
    why: 'a STEP assembly of parts that touch: non-manifold (83 edges)'
  - name: gmsh_component8
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/component8.step.gz
    prepare: gmsh
    expect: slice
  - name: gmsh_step_boundary_colors
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/api/step_boundary_colors.stp.gz
    prepare: gmsh
    expect: slice
  - name: gmsh_geo_primitives
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/primitives.geo
    prepare: gmsh
    expect: slice
    why: 'OpenCASCADE primitives side by side: many parts, some only surfaces (open)'
  - name: gmsh_geo_boolean
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/boolean.geo
    prepare: gmsh
    expect: slice
    why: a boolean of a box and a sphere with cylinders cut out
  - name: gmsh_geo_fillet
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/fillet.geo
    prepare: gmsh
    expect: slice
  - name: gmsh_geo_chamfer
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/chamfer.geo
    prepare: gmsh
    expect: slice
  - name: gmsh_geo_pipe
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/pipe.geo
    prepare: gmsh
    expect: slice
  - name: gmsh_geo_twist
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/twist.geo
    prepare: gmsh
    expect: slice
    why: 'volumes sharing faces: non-manifold'
  - name: gmsh_geo_thrusections
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/thrusections.geo
    prepare: gmsh
    expect: slice
    why: 'lofted sections, some only surfaces: open'
  - name: gmsh_geo_revolve
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/revolve.geo
    prepare: gmsh
    expect: slice
    why: 'revolved volumes sharing faces: non-manifold'
  - name: gmsh_geo_thicksolid
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/boolean/thicksolid.geo
    prepare: gmsh
    expect: slice
    why: 'a hollowed solid: thin walls'
  - name: gmsh_geo_piece
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/simple_geo/piece.geo
    prepare: gmsh
    expect: slice
    why: 'extruded volumes sharing faces: non-manifold'
  - name: gmsh_geo_hex
    kind: step_gmsh
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/doc/gmsh/demos/simple_geo/hex.geo
    prepare: gmsh
    expect: slice
  - name: freecad_sot23
    kind: step_gmsh
    package: freecad-common
    source: /usr/share/freecad/Mod/Idf/Idflibs/SOT23.stp
    prepare: gmsh
    expect: slice
    why: tiny SMD part (mm), open where its legs meet the body
  - name: freecad_tcmt1107_4
    kind: step_gmsh
    package: freecad-common
    source: /usr/share/freecad/Mod/Idf/Idflibs/TCMT1107_4.stp
    prepare: gmsh
    expect: slice
    why: a lathe insert
  - name: freecad_rlf_7030
    kind: step_gmsh
    package: freecad-common
    source: /usr/share/freecad/Mod/Idf/Idflibs/RLF_7030.stp
    prepare: gmsh
    expect: slice
    why: an SMD inductor
  - name: freecad_cap_50sgv_8_10
    kind: step_gmsh
    package: freecad-common
    source: /usr/share/freecad/Mod/Idf/Idflibs/CAP_50SGV_8_10.stp
    prepare: gmsh
    expect: slice
    why: an electrolytic capacitor
  - name: freecad_epl22_6_16
    kind: step_gmsh
    package: freecad-common
    source: /usr/share/freecad/Mod/Idf/Idflibs/EPL22_6_16.stp
    prepare: gmsh
    expect: slice
  - name: freecad_sot404
    kind: step_gmsh
    package: freecad-common
    source: /usr/share/freecad/Mod/Idf/Idflibs/SOT404.igs
    prepare: gmsh
    expect: slice
    why: an IGES file of an SMD part, open (32 edges)
  - name: freecad_msop_10
    kind: step_gmsh
    package: freecad-common
    source: /usr/share/freecad/Mod/Idf/Idflibs/MSOP_10.stp
    prepare: gmsh
    expect: slice
    why: tiny SMD part with ten legs
  - name: gmsh_lever_stl
    kind: other
    package: gmsh-doc
    source: /usr/share/doc/gmsh-doc/converters/stl_to_cartesian/lever.stl.gz
    prepare: copy
    expect: slice
    why: an STL from gmsh's converters
  - name: freecad_cube_stl
    kind: other
    package: freecad-common
    source: /usr/share/freecad/Mod/OpenSCAD/OpenSCADTest/data/Cube.stl
    prepare: copy
    expect: slice
    why: FreeCAD's test cube
  - name: cgal_pinion
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/pinion.off
    prepare: assimp
    expect: slice
    why: a pinion gear
  - name: cgal_knot1
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/knot1.off
    prepare: assimp
    expect: slice
    why: a knotted tube
  - name: cgal_fandisk
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/fandisk.off
    prepare: assimp
    expect: slice
    why: a CAD part with sharp features
  - name: cgal_elephant
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/elephant.off
    prepare: assimp
    expect: slice
  - name: cgal_elephant_with_holes
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/elephant-with-holes.off
    prepare: assimp
    expect: slice
    why: 'open: an elephant with holes cut in its surface'
  - name: cgal_anchor
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/anchor.off
    prepare: assimp
    expect: slice
  - name: cgal_couplingdown
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/couplingdown.off
    prepare: assimp
    expect: slice
    why: a coupling with holes
  - name: cgal_mushroom
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/mushroom.off
    prepare: assimp
    expect: slice
    why: 'open: a mushroom cap surface, not a solid'
  - name: cgal_cube_ouvert
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/cube-ouvert.off
    prepare: assimp
    expect: slice
    why: 'open: a cube missing one side face, so the contour of every layer is open (the slicer refuses it now: no closed contour)'
  - name: cgal_hedra_open
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/hedra_open.off
    prepare: assimp
    expect: slice
    why: 'open: a polyhedron missing faces (it slices now to 0.02 cm3: 139 of 141 layers dropped)'
  - name: cgal_joint
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/joint.off
    prepare: assimp
    expect: slice
  - name: cgal_blobby_3cc
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/blobby_3cc.off
    prepare: assimp
    expect: slice
    why: three separate components, open
  - name: cgal_cross
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/cross.off
    prepare: assimp
    expect: slice
  - name: cgal_mech_holes_shark
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/mech-holes-shark.off
    prepare: assimp
    expect: slice
    why: a mechanical part with open holes in its surface
  - name: cgal_eight
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/eight.off
    prepare: assimp
    expect: slice
    why: 'a figure eight: genus two'
  - name: cgal_pig
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/pig.off
    prepare: assimp
    expect: slice
    why: the pig, open (55 edges)
  - name: cgal_refined_elephant
    kind: cgal
    package: libcgal-demo
    source: /usr/share/doc/libcgal-dev/data.tar.gz
    member: data/meshes/refined_elephant.off
    prepare: assimp
    expect: slice
    why: 'huge for its size: a finely refined elephant'
