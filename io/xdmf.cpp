// SPDX-License-Identifier: MIT
#include "xdmf.hpp"

#include "provenance.hpp"

#include "text_file.hpp"

#include <filesystem>
#include <sstream>

namespace phistar::io {

namespace fs = std::filesystem;

void write_xdmf_sidecar(const std::string& xdmf_path, const std::string& h5_path,
                        std::uint64_t grains, const engine::Vec3& edges,
                        const std::vector<std::string>& extra) {
  const fs::path x(xdmf_path), h(h5_path);
  const std::string file = fs::absolute(x).parent_path() == fs::absolute(h).parent_path()
                               ? h.filename().string()
                               : h.string();
  const std::string n = std::to_string(grains);
  auto item = [&](const std::string& dims, const char* type, int precision,
                  const std::string& dataset) {
    return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" +
           std::to_string(precision) + "\" Format=\"HDF\">" + file + ":" + dataset + "</DataItem>";
  };
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<!-- written by phistar "
    << describe(this_build())
    << " -->\n<Xdmf Version=\"3.0\">\n "
       "<Domain>\n"
    << "  <Grid Name=\"grains\" GridType=\"Uniform\">\n"
    << "   <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
    << "\" NodesPerElement=\"1\"/>\n"
    << "   <Geometry GeometryType=\"XYZ\">\n    "
    << item(n + " 3", "Float", 8, "/particles/all/position") << "\n   </Geometry>\n";
  auto attribute = [&](const std::string& name, const char* type, int precision) {
    o << "   <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Node\">\n    "
      << item(n, type, precision, "/particles/all/" + name) << "\n   </Attribute>\n";
  };
  attribute("diameter", "Float", 8);
  attribute("species", "Int", 4);
  attribute("id", "Int", 8);
  for (const auto& name : extra) attribute(name, "Float", 8);
  o << "   <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n    "
    << item(n + " 3", "Float", 8, "/particles/all/velocity") << "\n   </Attribute>\n  </Grid>\n";
  // The periodic cell [0, L1] × [0, L2] × [0, L3] as one hexahedron, inline.
  o << "  <Grid Name=\"cell\" GridType=\"Uniform\">\n"
    << "   <Topology TopologyType=\"Hexahedron\" NumberOfElements=\"1\">\n"
    << "    <DataItem Dimensions=\"1 8\" NumberType=\"Int\" Format=\"XML\">0 1 2 3 4 5 6 "
       "7</DataItem>\n   </Topology>\n"
    << "   <Geometry GeometryType=\"XYZ\">\n    <DataItem Dimensions=\"8 3\" NumberType=\"Float\" "
       "Precision=\"8\" Format=\"XML\">";
  const int corners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                             {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (const auto& c : corners)
    o << "\n     " << c[0] * edges[0] << " " << c[1] * edges[1] << " " << c[2] * edges[2];
  o << "\n    </DataItem>\n   </Geometry>\n  </Grid>\n </Domain>\n</Xdmf>\n";
  write_text_atomically(xdmf_path, o.str());
}

}  // namespace phistar::io
