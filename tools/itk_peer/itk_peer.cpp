// ITK peer of viren-cli for tools/compare_itk_io.py (see CMakeLists.txt beside it).
//   itk_peer read IN                          read (int16), min/max: as `viren-cli info` does
//   itk_peer convert IN OUT                   read and write (gzip where the format has it)
//   itk_peer segment IN X Y Z LOWER UPPER OUT connected threshold from a world LPS seed, 0/1
//                                             uint8 mask written compressed: `viren-cli segment`
// Prints one JSON line with the seconds of the whole command.
#include <itkBinaryThresholdImageFilter.h>
#include <itkConnectedThresholdImageFilter.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkMinimumMaximumImageCalculator.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

using CT = itk::Image<short, 3>;
using Mask = itk::Image<unsigned char, 3>;

int main(int argc, char** argv) {
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (argc < 3) {
    std::fprintf(stderr, "usage: itk_peer read IN | convert IN OUT | segment IN X Y Z L U OUT\n");
    return 2;
  }
  const std::string cmd = argv[1];
  try {
    auto reader = itk::ImageFileReader<CT>::New();
    reader->SetFileName(argv[2]);
    if (cmd == "read" && argc == 3) {
      reader->Update();
      auto mm = itk::MinimumMaximumImageCalculator<CT>::New();
      mm->SetImage(reader->GetOutput());
      mm->Compute();
      std::printf("{\"seconds\": %.4f, \"min\": %d, \"max\": %d}\n", seconds(), mm->GetMinimum(),
                  mm->GetMaximum());
      return 0;
    }
    if (cmd == "convert" && argc == 4) {
      auto writer = itk::ImageFileWriter<CT>::New();
      writer->SetInput(reader->GetOutput());
      writer->SetFileName(argv[3]);
      writer->UseCompressionOn();
      writer->Update();
      std::printf("{\"seconds\": %.4f}\n", seconds());
      return 0;
    }
    if (cmd == "segment" && argc == 9) {
      reader->Update();
      CT::PointType p;
      for (int i = 0; i < 3; ++i) p[i] = std::atof(argv[3 + i]);
      CT::IndexType seed;
      if (!reader->GetOutput()->TransformPhysicalPointToIndex(p, seed)) {
        std::fprintf(stderr, "itk_peer: the seed is outside the volume\n");
        return 2;
      }
      auto grow = itk::ConnectedThresholdImageFilter<CT, Mask>::New();
      grow->SetInput(reader->GetOutput());
      grow->SetLower(static_cast<short>(std::atof(argv[6])));
      grow->SetUpper(static_cast<short>(std::atof(argv[7])));
      grow->SetReplaceValue(1);
      grow->AddSeed(seed);
      auto writer = itk::ImageFileWriter<Mask>::New();
      writer->SetInput(grow->GetOutput());
      writer->SetFileName(argv[8]);
      writer->UseCompressionOn();
      writer->Update();
      std::printf("{\"seconds\": %.4f}\n", seconds());
      return 0;
    }
  } catch (const itk::ExceptionObject& e) {
    std::fprintf(stderr, "itk_peer: %s\n", e.GetDescription());
    return 1;
  }
  std::fprintf(stderr, "itk_peer: bad arguments\n");
  return 2;
}
