// SPDX-License-Identifier: BSD-3-Clause
// png_check FILE WIDTH HEIGHT MIN_INK: exit 0 if the PNG has that size and at least MIN_INK of
// its pixels are not white (a blank or broken picture fails). Prints what it found.
#include <cstdio>
#include <cstdlib>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: png_check FILE WIDTH HEIGHT MIN_INK\n");
    return 2;
  }
  vtkNew<vtkPNGReader> r;
  if (!r->CanReadFile(argv[1])) {
    std::fprintf(stderr, "png_check: %s: not a PNG\n", argv[1]);
    return 1;
  }
  r->SetFileName(argv[1]);
  r->Update();
  vtkImageData* im = r->GetOutput();
  int d[3];
  im->GetDimensions(d);
  const int comps = im->GetNumberOfScalarComponents();
  long ink = 0;
  for (int y = 0; y < d[1]; ++y)
    for (int x = 0; x < d[0]; ++x) {
      const auto* p = static_cast<unsigned char*>(im->GetScalarPointer(x, y, 0));
      if (p[0] < 240 || (comps > 1 && p[1] < 240) || (comps > 2 && p[2] < 240)) ++ink;
    }
  const double share = static_cast<double>(ink) / (static_cast<double>(d[0]) * d[1]);
  std::printf("%s: %d x %d, %.4f not white\n", argv[1], d[0], d[1], share);
  const int w = std::atoi(argv[2]), h = std::atoi(argv[3]);
  return ((w <= 0 || d[0] == w) && (h <= 0 || d[1] == h) && share >= std::atof(argv[4])) ? 0 : 1;
}
