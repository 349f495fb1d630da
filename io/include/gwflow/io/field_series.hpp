#pragma once
// A time series of cell-centred fields on a structured (x, z) grid (the (x, z) model's output):
// one HDF5 file — `time`, the cell faces `x_faces` and `z_faces`, and per field a dataset
// [frame][z][x] — and the XDMF file beside it that ParaView opens as a temporal collection.
#include <string>
#include <vector>

namespace gwflow {

struct FieldSeries {
  std::vector<double> x_faces, z_faces;       // Nx + 1 and Nz + 1 [m]
  std::vector<double> times;                  // [s]
  std::vector<std::string> names;             // e.g. alpha_s, u_s
  // frames[k][f]: field f at time k, Nz × Nx values, x fastest.
  std::vector<std::vector<std::vector<double>>> frames;
};

// Throws std::runtime_error where the file cannot be written, std::invalid_argument where the
// frames do not match the grid.
void write_field_series_h5(const std::string& path, const FieldSeries& series);
// The XDMF text for `h5_name` (the HDF5 file's name as seen from the XDMF file's folder).
std::string field_series_xdmf(const std::string& h5_name, const FieldSeries& series);

}  // namespace gwflow
