#include "gwflow/io/field_series.hpp"

#include <fmt/core.h>
#include <hdf5.h>

#include <stdexcept>

namespace gwflow {
namespace {
void write_array(hid_t file, const std::string& name, const std::vector<hsize_t>& dims, const double* data) {
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t set = H5Dcreate2(file, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t written = set < 0 ? -1 : H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (written < 0) throw std::runtime_error("HDF5: cannot write " + name);
}
}  // namespace

void write_field_series_h5(const std::string& path, const FieldSeries& s) {
  const size_t nx = s.x_faces.size() - 1, nz = s.z_faces.size() - 1, frames = s.frames.size();
  if (s.x_faces.size() < 2 || s.z_faces.size() < 2 || frames != s.times.size() || frames == 0)
    throw std::invalid_argument(path + ": a field series needs a grid and one time per frame");
  std::vector<std::vector<double>> all(s.names.size());
  for (const auto& frame : s.frames) {
    if (frame.size() != s.names.size()) throw std::invalid_argument(path + ": a frame lacks fields");
    for (size_t f = 0; f < frame.size(); ++f) {
      if (frame[f].size() != nx * nz) throw std::invalid_argument(path + ": a field does not fit the grid");
      all[f].insert(all[f].end(), frame[f].begin(), frame[f].end());
    }
  }
  hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error(path + ": cannot create HDF5 file");
  try {
    write_array(file, "time", {frames}, s.times.data());
    write_array(file, "x_faces", {nx + 1}, s.x_faces.data());
    write_array(file, "z_faces", {nz + 1}, s.z_faces.data());
    for (size_t f = 0; f < s.names.size(); ++f) write_array(file, s.names[f], {frames, nz, nx}, all[f].data());
  } catch (...) {
    H5Fclose(file);
    throw;
  }
  if (H5Fclose(file) < 0) throw std::runtime_error(path + ": cannot close HDF5 file");
}

std::string field_series_xdmf(const std::string& h5, const FieldSeries& s) {
  const size_t nx = s.x_faces.size() - 1, nz = s.z_faces.size() - 1, frames = s.frames.size();
  std::string x = fmt::format(
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"series\" GridType=\"Collection\" "
      "CollectionType=\"Temporal\">\n");
  for (size_t k = 0; k < frames; ++k) {
    x += fmt::format("   <Grid Name=\"t{}\" GridType=\"Uniform\">\n    <Time Value=\"{:.9g}\"/>\n", k, s.times[k]);
    x += fmt::format("    <Topology TopologyType=\"2DRectMesh\" Dimensions=\"{} {}\"/>\n", nz + 1, nx + 1);
    x += fmt::format("    <Geometry GeometryType=\"VXVY\">\n     <DataItem Dimensions=\"{}\" Format=\"HDF\">{}:/x_faces</DataItem>\n"
                     "     <DataItem Dimensions=\"{}\" Format=\"HDF\">{}:/z_faces</DataItem>\n    </Geometry>\n",
                     nx + 1, h5, nz + 1, h5);
    for (const auto& name : s.names)
      x += fmt::format(
          "    <Attribute Name=\"{0}\" Center=\"Cell\">\n     <DataItem ItemType=\"HyperSlab\" Dimensions=\"{1} {2}\">\n"
          "      <DataItem Dimensions=\"3 3\" Format=\"XML\">{3} 0 0 1 1 1 1 {1} {2}</DataItem>\n"
          "      <DataItem Dimensions=\"{4} {1} {2}\" Format=\"HDF\">{5}:/{0}</DataItem>\n     </DataItem>\n    </Attribute>\n",
          name, nz, nx, k, frames, h5);
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x;
}

}  // namespace gwflow
