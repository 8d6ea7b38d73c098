#include "io/xdmf_writer.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "io/durable_file.hpp"
#include "io/hdf5_handle.hpp"
#include "io/hdf5_read.hpp"

namespace sphtask::io {

namespace {

// Text in XML: the five characters it reserves.
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

struct Dataset {
  std::string name;
  hsize_t rows = 0, columns = 1;  // (N) or (N, columns)
  std::string number_type;        // XDMF's Float, Int or UInt
  std::size_t precision = 8;
};

std::vector<Dataset> datasets_of(const detail::InputFile& in) {
  detail::require_group(in, "/PartType0");
  const h5::Group g(H5Gopen2(in.file.get(), "/PartType0", H5P_DEFAULT));
  hsize_t count = 0;
  if (H5Gget_num_objs(g.get(), &count) < 0) in.fail("/PartType0", "cannot list its datasets");
  std::vector<Dataset> out;
  for (hsize_t k = 0; k < count; ++k) {
    char name[256];
    if (H5Gget_objname_by_idx(g.get(), k, name, sizeof name) < 0 || H5Gget_objtype_by_idx(g.get(), k) != H5G_DATASET)
      continue;
    const h5::Dataset d(H5Dopen2(g.get(), name, H5P_DEFAULT));
    const h5::Dataspace space(d ? H5Dget_space(d.get()) : H5I_INVALID_HID);
    const h5::Type type(d ? H5Dget_type(d.get()) : H5I_INVALID_HID);
    if (!d || !space || !type) in.fail(std::string("/PartType0/") + name, "cannot be opened");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    hsize_t dims[2] = {0, 1};
    if (rank < 1 || rank > 2) continue;  // (no such dataset in a snapshot of ours)
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    const H5T_class_t cls = H5Tget_class(type.get());
    if (cls != H5T_FLOAT && cls != H5T_INTEGER) continue;
    const std::string number = cls == H5T_FLOAT ? "Float" : H5Tget_sign(type.get()) == H5T_SGN_2 ? "Int" : "UInt";
    out.push_back({name, dims[0], rank == 2 ? dims[1] : 1, number, H5Tget_size(type.get())});
  }
  return out;
}

std::string data_item(const std::string& file, const Dataset& d) {
  const std::string dims = d.columns == 1 ? fmt::format("{}", d.rows) : fmt::format("{} {}", d.rows, d.columns);
  return fmt::format(R"(<DataItem Dimensions="{}" NumberType="{}" Precision="{}" Format="HDF">{}:/PartType0/{}</DataItem>)",
                     dims, d.number_type, d.precision, escaped(file), escaped(d.name));
}

}  // namespace

std::string xdmf_grid(const std::string& path) {
  h5::silence_errors();
  const detail::InputFile in = detail::open_input(path);
  const auto time = detail::read_attribute(in, "/Header", "Time");
  if (!time || time->size() != 1) in.fail("/Header", "has no Time");
  const std::vector<Dataset> sets = datasets_of(in);
  const Dataset* coordinates = nullptr;
  for (const Dataset& d : sets)
    if (d.name == "Coordinates") coordinates = &d;
  if (!coordinates || coordinates->columns != 3) in.fail("/PartType0/Coordinates", "is missing or not (N, 3)");
  const std::string file = std::filesystem::path(path).filename().string();
  std::string xml = fmt::format("      <Grid Name=\"{}\" GridType=\"Uniform\">\n        <Time Value=\"{:.17g}\"/>\n",
                                escaped(std::filesystem::path(path).stem().string()), (*time)[0]);
  xml += fmt::format("        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", coordinates->rows);
  xml += fmt::format("        <Geometry GeometryType=\"XYZ\">\n          {}\n        </Geometry>\n", data_item(file, *coordinates));
  for (const Dataset& d : sets) {
    if (&d == coordinates || d.rows != coordinates->rows || (d.columns != 1 && d.columns != 3)) continue;
    xml += fmt::format("        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n          {}\n"
                       "        </Attribute>\n",
                       escaped(d.name), d.columns == 1 ? "Scalar" : "Vector", data_item(file, d));
  }
  return xml + "      </Grid>\n";
}

void write_xdmf(const std::string& xmf_path, const std::vector<std::string>& grids) {
  std::string xml =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf xmlns:xi=\"http://www.w3.org/2003/XInclude\" Version=\"3.0\">\n  <Domain>\n"
      "    <Grid Name=\"TimeSeries\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const std::string& g : grids) xml += g;
  xml += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_text_file(xmf_path, xml);
}

}  // namespace sphtask::io
