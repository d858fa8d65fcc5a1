// VTK's MetaImage reader (the one VTK 9.1 from Debian ships) reads a baked .mha back: the
// dimensions, origin, spacing, 3 components and the values, which are compared with the
// model evaluated independently (Model::evaluate).
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <array>
#include <cstdio>
#include <string>

#include "fieldcal/bake/field.h"
#include "fieldcal/bake/table.h"
#include "fieldcal/bake/writers.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/model/model.h"
#include "fieldcal/runtime/corrector.h"

using namespace fieldcal;
using namespace fieldcal::bake;
using Eigen::Vector3d;

TEST(BakeMhaVtk, MetaImageReaderReadsTheField) {
  // A non-affine model: kernel r^3 with a few non-zero coefficients.
  Model m;
  m.kernel = Kernel::polyharmonic(3);
  m.target = Target::Displacement;
  m.poly = PolyTail::Linear;
  m.centers = {Vector3d(10, 20, 30), Vector3d(80, 40, 60), Vector3d(50, 90, 20), Vector3d(30, 60, 90)};
  m.coefficients = {Vector3d(1e-5, -2e-5, 0), Vector3d(-1e-5, 1e-5, 2e-5), Vector3d(0, 1e-5, -1e-5), Vector3d(2e-5, 0, 1e-5)};
  m.polyCoefficients.row(0) << 1.0, -0.5, 0.25;
  m.polyCoefficients.row(1) << 0.01, 0.0, 0.0;
  Corrector c(m);
  CorrectorField cf(c);
  for (bool lps : {true, false}) {
    Frame frame;
    frame.scale = 10.0;  // cm -> mm
    if (lps) frame.sign = Vector3d(-1, -1, 1);
    FrameField field(cf, frame);
    Box box = {frame.toOut(Vector3d(0, 0, 0)), frame.toOut(Vector3d(100, 90, 80))};
    const Box b0 = box;
    box.lo = b0.lo.cwiseMin(b0.hi);
    box.hi = b0.lo.cwiseMax(b0.hi);
    const Grid grid = formatGrid(Format::Mha, box, 100.0, 0.0);
    const Table table = bakeTable(Format::Mha, grid, field, 1);
    const std::string path = ::testing::TempDir() + (lps ? "bake_lps.mha" : "bake_ras.mha");
    writeFileAtomically(path, metaImage(table));

    vtkNew<vtkMetaImageReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkImageData* image = reader->GetOutput();
    int dims[3];
    image->GetDimensions(dims);
    EXPECT_EQ(dims[0], grid.dims[0]);
    EXPECT_EQ(dims[1], grid.dims[1]);
    EXPECT_EQ(dims[2], grid.dims[2]);
    double origin[3], spacing[3];
    image->GetOrigin(origin);
    image->GetSpacing(spacing);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(origin[a], grid.origin[a]);
      EXPECT_EQ(spacing[a], 100.0);
    }
    vtkDataArray* values = image->GetPointData()->GetScalars();
    ASSERT_NE(values, nullptr);
    EXPECT_EQ(values->GetNumberOfComponents(), 3);
    ASSERT_EQ(std::size_t(values->GetNumberOfTuples()), grid.count());
    for (int k = 0; k < dims[2]; ++k)
      for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i) {
          double pt[3];
          image->GetPoint(image->ComputePointId(std::array<int, 3>{i, j, k}.data()), pt);
          const Vector3d q(pt[0], pt[1], pt[2]);
          // The tracker point (cm) this file point stands for, and its displacement in the file's axes.
          const Vector3d p = frame.toCal(q);
          const Vector3d expect = frame.toOut(m.evaluate(p)) - q;
          const double* got = values->GetTuple3(image->ComputePointId(std::array<int, 3>{i, j, k}.data()));
          EXPECT_LT((Vector3d(got[0], got[1], got[2]) - expect).norm(), 1e-9) << i << " " << j << " " << k;
        }
    std::remove(path.c_str());
  }
}
