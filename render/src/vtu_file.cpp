#include "cubepack/render/vtu_file.hpp"

#include <vtkNew.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <stdexcept>

#include "packing_grid.hpp"

namespace cubepack::render {

void writePackingVtu(const std::filesystem::path& path, const Snapshot& snapshot, const PackingFrame& frame) {
  const vtkSmartPointer<vtkUnstructuredGrid> grid = packingGrid(snapshot, frame);
  std::filesystem::path aside = path;
  aside += ".tmp";
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(aside.c_str());
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1) {
    std::filesystem::remove(aside);
    throw std::runtime_error("cannot write " + path.string());
  }
  std::filesystem::rename(aside, path);
}

}  // namespace cubepack::render
