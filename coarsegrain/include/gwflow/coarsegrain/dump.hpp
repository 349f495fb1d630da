#pragma once
// LIGGGHTS dump readers: `dump custom` particle frames (text, or LAMMPS' binary layout that
// LIGGGHTS 3.8 writes for a file name ending in .bin) and `dump local` contact frames from
// `compute pair/gran/local`. Streamed: a reader holds one frame at a time, so memory does not
// grow with the number of frames. Columns are found by name (the ITEM: ATOMS / ITEM: ENTRIES
// header; a binary dump has no header, so its column names come from the run manifest or the
// user). A frame that cannot be read is reported with file and line, skipped and counted.
#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace gwflow::cg {

// An input that cannot be used at all (missing file, missing column): names what and where.
struct DumpError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Box {
  std::array<double, 3> lo{}, hi{};
  std::array<bool, 3> periodic{};
  double length(int d) const { return hi[d] - lo[d]; }
};

// One frame's raw bytes as read, before parsing: reading is sequential and cheap, parsing (the
// costly part) runs on several threads.
struct RawFrame {
  std::string file;
  long first_line = 0;       // 1-based line of "ITEM: TIMESTEP" (text); 0 for binary
  long rows_first_line = 0;  // line of the first row (text)
  std::int64_t timestep = 0;
  std::int64_t rows = 0;    // atoms or entries announced by the header
  Box box;
  std::vector<std::string> columns;
  bool binary = false;
  std::string text;              // the rows, '\n'-separated (text)
  std::vector<double> values;    // rows × columns (binary)
  std::string problem;           // set when the frame is truncated: it will be skipped
};

// A parsed frame: rows × columns, row-major.
struct Table {
  std::int64_t timestep = 0;
  Box box;
  std::vector<std::string> columns;
  std::vector<double> values;
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  int column(const std::string& name) const;  // -1 if absent
  double at(std::size_t row, int col) const { return values[row * columns.size() + static_cast<std::size_t>(col)]; }
};

// Parse a frame's rows. Throws DumpError with "file:line: what" for a bad token or a row with
// the wrong number of values.
Table parse_frame(const RawFrame& raw);

// Reads the frames of one or more files in order (a glob's matches are sorted by the number in
// the name, so dump.1000 precedes dump.10000). Text or binary is chosen per file: binary when
// its name ends in .bin.
class FrameReader {
 public:
  // `binary_columns`: the column names of binary files (they carry none).
  FrameReader(std::vector<std::string> files, std::vector<std::string> binary_columns = {});
  ~FrameReader();
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;

  // Next frame's raw bytes; false at the end of the last file. A structurally broken frame
  // (bad header, truncated) comes back with `problem` set; the reader resynchronises at the next
  // "ITEM: TIMESTEP".
  bool next(RawFrame& frame);
  std::uint64_t bytes_read() const { return bytes_done_ + bytes_in_file_; }
  std::uint64_t bytes_total() const { return bytes_total_; }

 private:
  bool open_next_file();
  bool next_text(RawFrame& frame);
  bool next_binary(RawFrame& frame);
  bool read_line(std::string& line);

  std::vector<std::string> files_;
  std::vector<std::string> binary_columns_;
  std::size_t file_index_ = 0;
  std::FILE* fp_ = nullptr;
  bool binary_ = false;
  long line_ = 0;
  std::string pending_;  // a line read ahead ("ITEM: TIMESTEP" found while resynchronising)
  bool has_pending_ = false;
  std::uint64_t bytes_done_ = 0, bytes_in_file_ = 0, bytes_total_ = 0;
  char* line_buffer_ = nullptr;  // POSIX getline's buffer
  std::size_t line_capacity_ = 0;
};

// Files matching a glob pattern (or the one file named), ordered by the last number in the name.
std::vector<std::string> expand_glob(const std::string& pattern);

// The column layout of `compute pair/gran/local` output: LIGGGHTS writes the chosen keywords in a
// fixed order (pos, vel, id, force, force_normal, force_tangential, torque, history,
// contactArea, delta, contactPoint, as LIGGGHTS 3.8 writes them), whatever order the input names them in.
// With every keyword and a 3-value history (Hertz or Hooke with tangential history) that is 35
// columns. Returns the column names gwflow uses: x1 y1 z1 x2 y2 z2, vx1…, id1 id2 periodic,
// fx fy fz (on particle 1), fnx…, ftx…, tqx…, h1…, area, delta, cpx cpy cpz.
std::vector<std::string> contact_columns(const std::vector<std::string>& keywords, int history_values = 3);
const std::vector<std::string>& all_contact_keywords();

}  // namespace gwflow::cg
