// A host program in C++ against the installed package: includes every installed C++
// header (FIELDCAL_PUBLIC_HEADERS in core/CMakeLists.txt), loads a calibration with
// fieldcal::readCalibrationFile, corrects the x,y,z triples read from stdin with
// fieldcal::Corrector, and prints them with round-trip precision, each followed by the
// TrustEstimator's outside distance, Jacobian determinant and fold flag.
#include <fieldcal/fieldcal.h>
#include <fieldcal/base/errors.h>
#include <fieldcal/base/units.h>
#include <fieldcal/io/calibration.h>
#include <fieldcal/model/kernel.h>
#include <fieldcal/model/model.h>
#include <fieldcal/model/model_spec.h>
#include <fieldcal/model/selection_record.h>
#include <fieldcal/quality/reading_quality.h>
#include <fieldcal/runtime/corrector.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: correct_points_cpp CAL.json < points\n");
    return 2;
  }
  try {
    const fieldcal::Calibration cal = fieldcal::readCalibrationFile(argv[1]);
    const fieldcal::Corrector corrector(cal.model);
    const fieldcal::TrustEstimator trust(corrector);
    std::fprintf(stderr, "calibration in %s, %zu centres\n", fieldcal::unitName(cal.unit),
                 corrector.centerCount());
    double in[3], out[3];
    while (std::scanf("%lf,%lf,%lf", &in[0], &in[1], &in[2]) == 3) {
      corrector.correct(in, out);
      const fieldcal::ReadingQuality q = trust.assess(in);
      std::printf("%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", out[0], out[1], out[2], q.outsideDistance,
                  q.jacobianDet, q.fold ? 1 : 0);
    }
  } catch (const fieldcal::InputError& e) {
    std::fprintf(stderr, "cannot load %s: %s\n", argv[1], e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
