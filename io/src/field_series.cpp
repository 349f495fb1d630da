#include "gwflow/io/field_series.hpp"

#include <fmt/core.h>
#include <hdf5.h>

#include <algorithm>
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
void write_text_attribute(hid_t file, const std::string& name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t written = attr < 0 ? -1 : H5Awrite(attr, type, value.c_str());
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  if (written < 0) throw std::runtime_error("HDF5: cannot write the attribute " + name);
}

std::string read_text_attribute(hid_t file, const std::string& name) {
  hid_t attr = H5Aopen(file, name.c_str(), H5P_DEFAULT);
  if (attr < 0) throw std::runtime_error("no attribute " + name);
  hid_t type = H5Aget_type(attr);
  std::string value(H5Tget_size(type), '\0');
  hid_t memory = H5Tcopy(H5T_C_S1);
  H5Tset_size(memory, value.size());
  const herr_t read = H5Aread(attr, memory, value.data());
  H5Tclose(memory);
  H5Tclose(type);
  H5Aclose(attr);
  if (read < 0) throw std::runtime_error("cannot read the attribute " + name);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

// A dataset's values and shape.
std::vector<double> read_array(hid_t file, const std::string& name, std::vector<size_t>& shape) {
  hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0) throw std::runtime_error("no dataset " + name);
  hid_t space = H5Dget_space(set);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  size_t count = 1;
  shape.clear();
  for (hsize_t d : dims) {
    shape.push_back(d);
    count *= d;
  }
  std::vector<double> v(count);
  const herr_t read = count == 0 ? 0 : H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(space);
  H5Dclose(set);
  if (read < 0) throw std::runtime_error("cannot read dataset " + name);
  return v;
}
}  // namespace

const FieldSeries::Array* FieldSeries::find(const std::string& name) const {
  for (const Array& a : extra)
    if (a.name == name) return &a;
  return nullptr;
}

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
    std::string names;
    for (const auto& n : s.names) names += (names.empty() ? "" : ",") + n;
    write_text_attribute(file, "field_names", names);
    for (const auto& a : s.extra) write_array(file, a.name, std::vector<hsize_t>(a.shape.begin(), a.shape.end()), a.values.data());
    for (const auto& [k, v] : s.attributes) write_text_attribute(file, k, v);
  } catch (...) {
    H5Fclose(file);
    throw;
  }
  if (H5Fclose(file) < 0) throw std::runtime_error(path + ": cannot close HDF5 file");
}

FieldSeries read_field_series_h5(const std::string& path, const std::vector<std::string>& extra_names,
                                 const std::vector<std::string>& attribute_names) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the errors are said once, by the exception
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error(path + ": cannot open it as an HDF5 file");
  FieldSeries s;
  try {
    std::vector<size_t> shape;
    s.times = read_array(file, "time", shape);
    s.x_faces = read_array(file, "x_faces", shape);
    s.z_faces = read_array(file, "z_faces", shape);
    const std::string names = read_text_attribute(file, "field_names");
    for (size_t at = 0; at <= names.size();) {
      const size_t comma = std::min(names.find(',', at), names.size());
      if (comma > at) s.names.push_back(names.substr(at, comma - at));
      at = comma + 1;
    }
    const size_t frames = s.times.size(), cells = (s.x_faces.size() - 1) * (s.z_faces.size() - 1);
    s.frames.assign(frames, std::vector<std::vector<double>>(s.names.size()));
    for (size_t f = 0; f < s.names.size(); ++f) {
      const std::vector<double> all = read_array(file, s.names[f], shape);
      if (all.size() != frames * cells) throw std::runtime_error("dataset " + s.names[f] + " does not fit the grid");
      for (size_t k = 0; k < frames; ++k) s.frames[k][f].assign(all.begin() + k * cells, all.begin() + (k + 1) * cells);
    }
    for (const auto& name : extra_names) {
      FieldSeries::Array a{name, {}, {}};
      a.values = read_array(file, name, a.shape);
      s.extra.push_back(std::move(a));
    }
    for (const auto& name : attribute_names) s.attributes.emplace_back(name, read_text_attribute(file, name));
  } catch (const std::exception& e) {
    H5Fclose(file);
    throw std::runtime_error(path + ": " + e.what());
  }
  H5Fclose(file);
  return s;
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
