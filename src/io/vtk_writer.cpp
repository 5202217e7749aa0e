#include "io/vtk_writer.hpp"

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "io/atomic_file.hpp"

namespace af {
namespace {

// An appended-data block under construction: each array gets its XML element (with its offset
// into the block) and its bytes, prefixed by their byte count (header_type="UInt64").
class Appended {
 public:
  template <class T>
  std::string array(const char* type, const std::string& name, const std::vector<T>& v,
                    int components = 1) {
    char head[256];
    std::snprintf(head, sizeof head,
                  "<DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" "
                  "format=\"appended\" offset=\"%zu\"/>\n",
                  type, name.c_str(), components, bytes_.size());
    const std::uint64_t n = v.size() * sizeof(T);
    bytes_.append(reinterpret_cast<const char*>(&n), sizeof n);
    bytes_.append(reinterpret_cast<const char*>(v.data()), n);
    return head;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

std::vector<double> xyz(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out(3 * a.size(), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) out[3 * i] = a[i], out[3 * i + 1] = b[i];
  return out;
}

std::string finish(const std::string& type, const std::string& body, const Appended& data) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"" + type +
                  "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n" +
                  body + "<AppendedData encoding=\"raw\">\n_";
  s += data.bytes();
  s += "\n</AppendedData>\n</VTKFile>\n";
  return s;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

void write_vtp(const std::filesystem::path& path, const GrainFrame& f) {
  f.check_sizes(path.string());
  const std::size_t n = f.size();
  Appended a;
  std::string point_data;
  point_data += a.array("UInt32", "id", f.id);
  point_data += a.array("Float64", "radius", f.radius);
  point_data += a.array("Float64", "mass", f.mass);
  point_data += a.array("Float64", "velocity", xyz(f.vx, f.vy), 3);
  point_data += a.array("Float64", "force", xyz(f.fx, f.fy), 3);
  point_data += a.array("Float64", "fluid_force", xyz(f.ffx, f.ffy), 3);
  point_data += a.array("Float64", "contact_force", f.contact_force);
  point_data += a.array("UInt32", "contacts", f.contacts);
  point_data += a.array("Float64", "P_par", f.p_par);
  const std::string points = a.array("Float64", "Points", xyz(f.x, f.y), 3);
  std::vector<std::int64_t> conn(n), offs(n);
  for (std::size_t i = 0; i < n; ++i) conn[i] = static_cast<std::int64_t>(i), offs[i] = conn[i] + 1;
  const std::string verts =
      a.array("Int64", "connectivity", conn) + a.array("Int64", "offsets", offs);
  const std::string body =
      "<PolyData>\n<FieldData>\n<DataArray type=\"Float64\" Name=\"TimeValue\" "
      "NumberOfTuples=\"1\" format=\"ascii\">" +
      num(f.time) + "</DataArray>\n</FieldData>\n" + "<Piece NumberOfPoints=\"" +
      std::to_string(n) + "\" NumberOfVerts=\"" + std::to_string(n) +
      "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n" +
      "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n" + point_data + "</PointData>\n" +
      "<Points>\n" + points + "</Points>\n<Verts>\n" + verts + "</Verts>\n</Piece>\n</PolyData>\n";
  write_file_atomic(path, finish("PolyData", body, a));
}

void write_vti(const std::filesystem::path& path,
               const std::vector<std::pair<std::string, const Field2D*>>& fields, double time) {
  if (fields.empty()) throw std::runtime_error(path.string() + ": no fields to write");
  const Field2D& g = *fields.front().second;
  Appended a;
  std::string cell_data;
  for (const auto& [name, f] : fields) {
    if (f->nx != g.nx || f->ny != g.ny || f->dx != g.dx || f->dy != g.dy)
      throw std::runtime_error(path.string() + ": field " + name + " is on another grid");
    cell_data += a.array("Float64", name, f->data);
  }
  const std::string extent = "0 " + std::to_string(g.nx) + " 0 " + std::to_string(g.ny) + " 0 0";
  const std::string body = "<ImageData WholeExtent=\"" + extent + "\" Origin=\"0 0 0\" Spacing=\"" +
                           num(g.dx) + " " + num(g.dy) + " " + num(g.dx) +
                           "\">\n<FieldData>\n<DataArray type=\"Float64\" "
                           "Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" +
                           num(time) + "</DataArray>\n</FieldData>\n<Piece Extent=\"" + extent +
                           "\">\n<CellData>\n" + cell_data +
                           "</CellData>\n</Piece>\n</ImageData>\n";
  write_file_atomic(path, finish("ImageData", body, a));
}

void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& entries) {
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& [t, file] : entries)
    s += "<DataSet timestep=\"" + num(t) + "\" group=\"\" part=\"0\" file=\"" + file + "\"/>\n";
  s += "</Collection>\n</VTKFile>\n";
  write_file_atomic(path, s);
}

}  // namespace af
