<!--
  Starts printer_driver_node, which prints the G-code streamed on /printer/gcode on a Marlin printer:
    roslaunch nonplanar_slicer driver.launch port:=/dev/ttyACM0
    rosrun nonplanar_slicer stream_gcode part.gcode
  With a virtual printer instead of a real one (its pseudo-terminal appears at $(arg port); it buffers
  like Marlin and moves in real time unless told otherwise):
    roslaunch nonplanar_slicer driver.launch virtual_printer:=true port:=/tmp/nps_printer
  and its options through virtual_printer_args: a time scale (0.01 prints a hundred times faster
  than real time), ADVANCED_OK, faults (the options of nps_virtual_printer's help text).
-->
<launch>
  <arg name="port" default="/dev/ttyACM0" doc="serial device of the printer (or where the virtual printer links its pty)"/>
  <arg name="baud" default="250000"/>
  <arg name="lines_in_flight" default="4" doc="numbered lines sent ahead of their ok (never more than Marlin's BUFSIZE, 4)"/>
  <arg name="reply_timeout" default="5.0" doc="seconds of silence before the driver asks (M105) which lines the printer executed"/>
  <arg name="buffer_chunks" default="8" doc="G-code chunks the driver holds (the room it offers streamers)"/>
  <arg name="reconnect_interval" default="1.0" doc="seconds between attempts to reopen a missing or lost port"/>
  <arg name="virtual_printer" default="false" doc="also start nps_virtual_printer on $(arg port)"/>
  <arg name="virtual_printer_args" default="" doc="more options of nps_virtual_printer (time scale, faults, log, advanced ok)"/>

  <node if="$(arg virtual_printer)" pkg="nonplanar_slicer" type="nps_virtual_printer" name="virtual_printer"
        args="--link $(arg port) --baud $(arg baud) $(arg virtual_printer_args)" output="screen"/>

  <node pkg="nonplanar_slicer" type="printer_driver_node" name="printer_driver" output="screen">
    <param name="port" value="$(arg port)"/>
    <param name="baud" value="$(arg baud)"/>
    <param name="lines_in_flight" value="$(arg lines_in_flight)"/>
    <param name="reply_timeout" value="$(arg reply_timeout)"/>
    <param name="buffer_chunks" value="$(arg buffer_chunks)"/>
    <param name="reconnect_interval" value="$(arg reconnect_interval)"/>
  </node>
</launch>
