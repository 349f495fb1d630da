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
  // More datasets beside the fields (a restart's state and history), each with its shape, and
  // text attributes (a restart's parameters).
  struct Array {
    std::string name;
    std::vector<size_t> shape;
    std::vector<double> values;
  };
  std::vector<Array> extra;
  std::vector<std::pair<std::string, std::string>> attributes;
  const Array* find(const std::string& name) const;
};

// Throws std::runtime_error where the file cannot be written, std::invalid_argument where the
// frames do not match the grid.
void write_field_series_h5(const std::string& path, const FieldSeries& series);
// What write_field_series_h5 wrote: the fields (the file's `field_names` attribute names them), the
// extras `extra_names` and the text attributes `attribute_names`. Throws std::runtime_error naming
// the file and what is wrong with it.
FieldSeries read_field_series_h5(const std::string& path, const std::vector<std::string>& extra_names,
                                 const std::vector<std::string>& attribute_names = {});
// The XDMF text for `h5_name` (the HDF5 file's name as seen from the XDMF file's folder).
std::string field_series_xdmf(const std::string& h5_name, const FieldSeries& series);

}  // namespace gwflow
