// A real XDMF reader over a run's BASENAME.xmf: libXdmf 3 (Debian's libxdmf-dev, the library
// ParaView's reader is built on) reads the XML, follows each DataItem into its HDF5 file and
// returns the values. Prints, per grid of the temporal collection, its time and point count and,
// per geometry and attribute, the value count and the sum of the values, for
// tests/cli/xdmf.py to compare with the snapshots read directly.
#include <XdmfAttribute.hpp>
#include <XdmfDomain.hpp>
#include <XdmfGeometry.hpp>
#include <XdmfGridCollection.hpp>
#include <XdmfReader.hpp>
#include <XdmfTime.hpp>
#include <XdmfTopology.hpp>
#include <XdmfUnstructuredGrid.hpp>

#include <cstdio>
#include <exception>

namespace {
double sum_of(const shared_ptr<XdmfArray>& a) {
  double s = 0;
  for (unsigned k = 0; k < a->getSize(); ++k) s += a->getValue<double>(k);
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: xdmf_read FILE.xmf\n");
    return 2;
  }
  try {
    const shared_ptr<XdmfDomain> domain = shared_dynamic_cast<XdmfDomain>(XdmfReader::New()->read(argv[1]));
    if (!domain || domain->getNumberGridCollections() != 1) {
      std::fprintf(stderr, "xdmf_read: %s: expected one grid collection\n", argv[1]);
      return 1;
    }
    const shared_ptr<XdmfGridCollection> series = domain->getGridCollection(0);
    for (unsigned g = 0; g < series->getNumberUnstructuredGrids(); ++g) {
      const shared_ptr<XdmfUnstructuredGrid> grid = series->getUnstructuredGrid(g);
      const shared_ptr<XdmfGeometry> geometry = grid->getGeometry();
      geometry->read();
      std::printf("grid %s time %.17g points %u\n", grid->getName().c_str(), grid->getTime()->getValue(),
                  geometry->getNumberPoints());
      std::printf("  geometry Coordinates %u %.17g\n", geometry->getSize(), sum_of(geometry));
      for (unsigned k = 0; k < grid->getNumberAttributes(); ++k) {
        const shared_ptr<XdmfAttribute> a = grid->getAttribute(k);
        a->read();
        std::printf("  attribute %s %u %.17g\n", a->getName().c_str(), a->getSize(), sum_of(a));
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xdmf_read: %s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
