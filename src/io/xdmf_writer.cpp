#include "io/xdmf_writer.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "io/atomic_file.hpp"

namespace segflow {

namespace {
std::string xml_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

void data_item(std::ostream& os, std::size_t rows, std::size_t cols, const std::string& h5, const std::string& ds,
               const char* indent) {
  os << indent << "<DataItem Dimensions=\"" << rows << " " << cols
     << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << xml_escape(h5) << ":" << xml_escape(ds)
     << "</DataItem>\n";
}
}  // namespace

std::string xdmf_path_for(const std::string& h5_path) {
  std::filesystem::path p(h5_path);
  p.replace_extension(".xdmf");
  return p.string();
}

void write_xdmf(const std::string& xdmf_path, const std::string& h5_file, const std::vector<XdmfCurvilinearGrid>& grids,
                double time) {
  std::ostringstream os;
  os.precision(17);
  os << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
     << "    <Grid Name=\"segflow\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
     << "      <Time Value=\"" << time << "\"/>\n";
  for (const auto& g : grids) {
    if (g.node_rows < 2 || g.node_cols < 2) throw std::invalid_argument("XDMF grid '" + g.name + "' needs 2 x 2 nodes");
    os << "      <Grid Name=\"" << xml_escape(g.name) << "\" GridType=\"Uniform\">\n"
       << "        <Topology TopologyType=\"2DSMesh\" Dimensions=\"" << g.node_rows << " " << g.node_cols << "\"/>\n"
       << "        <Geometry GeometryType=\"X_Y\">\n";
    data_item(os, g.node_rows, g.node_cols, h5_file, g.x_dataset, "          ");
    data_item(os, g.node_rows, g.node_cols, h5_file, g.y_dataset, "          ");
    os << "        </Geometry>\n";
    for (const auto& a : g.cell_attributes) {
      os << "        <Attribute Name=\"" << xml_escape(a.name) << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
      data_item(os, g.node_rows - 1, g.node_cols - 1, h5_file, a.dataset, "          ");
      os << "        </Attribute>\n";
    }
    os << "      </Grid>\n";
  }
  os << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_text_atomically(xdmf_path, os.str());
}

}  // namespace segflow
