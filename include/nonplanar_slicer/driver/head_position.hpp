// Where the printhead is, followed from the G-code lines the printer acknowledged: X, Y, Z in
// millimetres (G0/G1/G28/G92, G90/G91, G20/G21) and the layer from the slicer's ;LAYER_CHANGE comments.
#pragma once

#include <string_view>

namespace nps::driver {

// Follows the head through acknowledged lines, in job order. Before any move the head is at the
// home position 0, 0, 0 (so the URDF's joints read 0 there).
class HeadPosition {
 public:
  // Reads one line as written in the job (comments allowed; an empty line changes nothing).
  void on_acknowledged_line(std::string_view raw_line);
  // Forgets the position and layer of the last job (for a new job; the head stays where it is).
  void start_job();

  // The machine position in millimetres (G92 shifts the G-code coordinates, not the head).
  double x_mm() const { return machine_[0]; }
  double y_mm() const { return machine_[1]; }
  double z_mm() const { return machine_[2]; }
  // 0-based index of the layer being printed, -1 before the first ;LAYER_CHANGE.
  int layer() const { return layer_; }

 private:
  void on_command(std::string_view command);

  double machine_[3] = {0, 0, 0};
  double offset_[3] = {0, 0, 0};  // machine = G-code coordinate + offset (set by G92)
  bool relative_ = false;         // G91
  double mm_per_unit_ = 1.0;      // 25.4 after G20
  int layer_ = -1;
};

}  // namespace nps::driver
