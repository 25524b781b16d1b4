// viren_image_compare ACTUAL.png BASELINE_NAME TOLERANCE MAX_FRACTION
#include <QGuiApplication>
#include <QImage>
#include <iostream>

#include "ImageCompare.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: viren_image_compare ACTUAL.png BASELINE_NAME TOLERANCE MAX_FRACTION\n";
    return 2;
  }
  const QImage actual(argv[1]);
  if (actual.isNull()) {
    std::cerr << "cannot read " << argv[1] << "\n";
    return 2;
  }
  const std::string why =
      viren::test::checkBaseline(actual, argv[2], std::atoi(argv[3]), std::atof(argv[4]));
  if (!why.empty()) {
    std::cerr << why << "\n";
    return 1;
  }
  std::cout << "matches baseline " << argv[2] << "\n";
  return 0;
}
