# A numbered piece of a G-code job, streamed to the printer driver on /printer/gcode.
# The driver reports on /printer/status which chunks it holds and how much room it has; a
# streamer never sends past that room and re-sends what the status shows missing.
string job_id          # names the job; a chunk of another job than the driver's current one is refused
uint32 seq             # 0, 1, 2, ... within the job
uint32 first_line      # index in the job's G-code of lines[0] (0-based), for progress and errors
string[] lines         # G-code lines as written (comments allowed; the driver strips them)
uint32 total_lines     # lines in the whole job (0 = not known yet)
bool last              # true on the job's final chunk
