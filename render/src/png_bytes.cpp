#include "cubepack/render/png_bytes.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace cubepack::render {

void writeBytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::filesystem::path aside = path;
  aside += ".tmp";
  {
    std::ofstream out(aside, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.close();  // the bytes reach the file here: a full disk shows now
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::error_code ignored;
      std::filesystem::remove(aside, ignored);
      throw std::runtime_error("cannot write " + path.string() + ": " + reason);
    }
  }
  std::filesystem::rename(aside, path);
}

RgbImage decodePng(const std::vector<std::uint8_t>& png) {
  vtkNew<vtkPNGReader> reader;
  reader->SetMemoryBuffer(png.data());
  reader->SetMemoryBufferLength(static_cast<vtkIdType>(png.size()));
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3] = {0, 0, 0};
  image->GetDimensions(dims);
  const int components = image->GetNumberOfScalarComponents();
  if (dims[0] < 1 || dims[1] < 1 || components < 3 || image->GetScalarType() != VTK_UNSIGNED_CHAR)
    throw std::runtime_error("not an 8-bit RGB PNG");
  RgbImage out;
  out.width = dims[0];
  out.height = dims[1];
  out.pixels.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  // VTK's rows run from the bottom.
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const auto* p = static_cast<const std::uint8_t*>(image->GetScalarPointer(x, out.height - 1 - y, 0));
      std::uint8_t* q = &out.pixels[(static_cast<std::size_t>(y) * out.width + x) * 3];
      q[0] = p[0];
      q[1] = p[1];
      q[2] = p[2];
    }
  }
  return out;
}

}  // namespace cubepack::render
