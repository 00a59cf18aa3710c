# What the printer driver holds and does, published on /printer/status (latched, and whenever it changes).
Header header
string job_id
string state            # idle | connecting | printing | paused | cancelled | done | error | halted
uint32 next_seq         # every chunk before this one has been received
uint32[] held_seqs      # chunks received beyond next_seq (a streamer re-sends the gaps)
uint32 room             # chunks the driver can still take, counted from next_seq
uint32 lines_acknowledged   # G-code lines of the job the printer has acknowledged
uint32 total_lines
int32 layer             # from the ;LAYER_CHANGE / ;Z: comments of acknowledged lines, -1 if none yet
float64 hotend_temperature
float64 hotend_target
float64 bed_temperature
float64 bed_target
string message          # the last error or warning, in words
