#include "imaging/affine_registration.h"
#include "imaging/itk_images.h"

#include <cmath>
#include <itkAffineTransform.h>
#include <itkBinaryThresholdImageFilter.h>
#include <itkCorrelationImageToImageMetricv4.h>
#include <itkImageMaskSpatialObject.h>
#include <itkObjectToObjectMultiMetricv4.h>
#include <itkRegularStepGradientDescentOptimizerv4.h>
#include <itkSignedMaurerDistanceMapImageFilter.h>
#include <itkSmoothingRecursiveGaussianImageFilter.h>

namespace heart
{
namespace
{
using Volume = itk::Image<float, 3>;
using Transform = itk::AffineTransform<double, 3>;
using SliceMetric = itk::CorrelationImageToImageMetricv4<Volume, Volume>;

/// The slices' metrics averaged: ITK's multi-metric takes the first metric's
/// value and the sum of the derivatives each scaled to unit length, so that
/// a slice far from its optimum would weigh as much as one at it; here the
/// mean of the values and of the derivatives, the derivative of the value.
class SliceMean : public itk::ObjectToObjectMultiMetricv4<3, 3, Volume>
{
public:
  using Self = SliceMean;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  MeasureType GetValue() const override
  {
    MeasureType sum = 0;
    for (const auto& m : GetMetricQueue())
      sum += m->GetValue();
    return sum / GetNumberOfMetrics();
  }
  void GetValueAndDerivative(MeasureType& value, DerivativeType& derivative) const override
  {
    derivative.SetSize(GetNumberOfParameters());
    derivative.Fill(0);
    value = 0;
    for (const auto& m : GetMetricQueue())
    {
      MeasureType v;
      DerivativeType d;
      m->GetValueAndDerivative(v, d);
      value += v / GetNumberOfMetrics();
      derivative += d / static_cast<double>(GetNumberOfMetrics());
    }
  }
};

/// One of the model's fields on its grid.
template <typename Image, typename T>
typename Image::Pointer model_grid(const VolumeImage& model, const std::vector<T>& values)
{
  auto image = Image::New();
  typename Image::RegionType region;
  region.SetSize({static_cast<itk::SizeValueType>(model.size[0]),
                  static_cast<itk::SizeValueType>(model.size[1]),
                  static_cast<itk::SizeValueType>(model.size[2])});
  image->SetRegions(region);
  image->Allocate();
  std::copy(values.begin(), values.end(), image->GetBufferPointer());
  typename Image::SpacingType spacing;
  spacing.Fill(model.spacing);
  image->SetSpacing(spacing);
  image->SetOrigin(model.origin.data());
  return image;
}

using Mask = itk::ImageMaskSpatialObject<3>;

/// The model's heart widened by `band_mm`.
Mask::Pointer heart_band(const VolumeImage& model, double band_mm)
{
  auto distance = itk::SignedMaurerDistanceMapImageFilter<Mask::ImageType, Volume>::New();
  distance->SetInput(model_grid<Mask::ImageType>(model, model.heart));
  distance->SetUseImageSpacing(true);
  distance->SetSquaredDistance(false);
  distance->SetInsideIsPositive(false);
  auto band = itk::BinaryThresholdImageFilter<Volume, Mask::ImageType>::New();
  band->SetInput(distance->GetOutput());
  band->SetUpperThreshold(band_mm);
  band->SetInsideValue(1);
  band->SetOutsideValue(0);
  band->Update();
  auto mask = Mask::New();
  mask->SetImage(band->GetOutput());
  mask->Update();
  return mask;
}

Volume::Pointer moving_image(const VolumeImage& model, double smoothing_mm)
{
  const Volume::Pointer image = model_grid<Volume>(model, model.values);
  // Smoothed, so that the metric sees an edge a few millimetres away (the
  // capture range) and the slices' blur across their thickness.
  auto smooth = itk::SmoothingRecursiveGaussianImageFilter<Volume, Volume>::New();
  smooth->SetInput(image);
  smooth->SetSigma(smoothing_mm);
  smooth->Update();
  return smooth->GetOutput();
}

/// A slice's frame as a 3D image one voxel (its thickness) deep.
Volume::Pointer fixed_image(const CineSlice& slice, int phase)
{
  auto image = itk_images::slice_volume<Volume>(slice.geometry);
  std::copy(slice.frames[phase].begin(), slice.frames[phase].end(), image->GetBufferPointer());
  return image;
}

/// The slice's pixel centres inside `band` and below the model's base.
SliceMetric::FixedSampledPointSetType::Pointer compared_pixels(const SliceGeometry& g,
                                                               const Mask& band,
                                                               const ModelFrame& frame)
{
  auto points = SliceMetric::FixedSampledPointSetType::New();
  itk::IdentifierType id = 0;
  for (int j = 0; j < g.size[1]; ++j)
    for (int i = 0; i < g.size[0]; ++i)
    {
      SliceMetric::FixedSampledPointSetType::PointType p;
      const Vec3 x = g.point(i, j);
      std::copy(x.begin(), x.end(), p.Begin());
      if (dot(x - frame.base_point, frame.base_normal) < 0 && band.IsInsideInWorldSpace(p))
        points->SetPoint(id++, p);
    }
  return points;
}
} // namespace

AffineRegistration register_affine(const VolumeImage& model, const CineExamination& exam,
                                   int phase, const ModelFrame& frame,
                                   const AffineRegistrationOptions& options)
{
  const Volume::Pointer moving = moving_image(model, options.smoothing_mm);
  // The pixels compared are chosen once, not where the moving heart's band
  // falls: a moving choice lets the registration drop the pixels that do
  // not match (on the shared examination it grew the heart by 21 %, the
  // fixed choice by 10 %).
  const Mask::Pointer band = heart_band(model, options.band_mm);
  auto transform = Transform::New();
  Transform::InputPointType c;
  std::copy(frame.centre.begin(), frame.centre.end(), c.Begin());
  transform->SetCenter(c);
  auto metric = SliceMean::New();
  // The parameters' scales: a matrix entry moves a point r mm from the
  // centre by r mm per unit, a translation 1 mm (ITK's physical-shift
  // estimate), r the RMS distance of the sampled pixels from the centre.
  double r2 = 0;
  std::size_t samples = 0;
  for (const auto* group : {&exam.short_axis, &exam.long_axis})
    for (const CineSlice& slice : *group)
    {
      const auto points = compared_pixels(slice.geometry, *band, frame);
      // Too few pixels for a correlation: the slice misses the heart.
      if (points->GetNumberOfPoints() < 100)
        continue;
      for (auto p = points->GetPoints()->Begin(); p != points->GetPoints()->End(); ++p)
        for (int d = 0; d < 3; ++d)
          r2 += (p->Value()[d] - frame.centre[d]) * (p->Value()[d] - frame.centre[d]);
      samples += points->GetNumberOfPoints();
      auto m = SliceMetric::New();
      m->SetFixedImage(fixed_image(slice, phase));
      m->SetMovingImage(moving);
      m->SetMovingTransform(transform);
      m->SetFixedSampledPointSet(points);
      m->SetUseSampledPointSet(true);
      // One work unit: sums in one order, the same on every machine.
      m->SetMaximumNumberOfWorkUnits(1);
      metric->AddMetric(m);
    }
  if (metric->GetNumberOfMetrics() == 0)
    throw InputError("affine refinement: no slice crosses the placed heart");
  const double r = std::sqrt(r2 / samples);
  metric->Initialize();

  AffineRegistration result;
  result.metric_before = metric->GetValue();
  auto optimiser = itk::RegularStepGradientDescentOptimizerv4<double>::New();
  optimiser->SetMetric(metric);
  itk::OptimizerParameters<double> scales(transform->GetNumberOfParameters());
  for (unsigned p = 0; p < scales.size(); ++p)
    scales[p] = p < 9 ? r * r : 1;
  optimiser->SetScales(scales);
  optimiser->SetLearningRate(options.step_mm);
  // Stopped by its step, halved at each turn back, not by the gradient's
  // size: a correlation's gradient is small (ITK's default tolerance, 1e-4,
  // stopped it 1 mm short on the synthetic examination).
  optimiser->SetMinimumStepLength(1e-3 * options.step_mm);
  optimiser->SetGradientMagnitudeTolerance(1e-12);
  optimiser->SetRelaxationFactor(0.5);
  optimiser->SetNumberOfIterations(options.iterations);
  optimiser->SetReturnBestParametersAndValue(true);
  optimiser->SetNumberOfWorkUnits(1);
  optimiser->StartOptimization();

  result.metric_after = metric->GetValue();
  result.iterations = static_cast<int>(optimiser->GetCurrentIteration());
  result.stop = optimiser->GetStopConditionDescription();
  // ITK maps the fixed pixels into the moving model: the model moves by
  // the inverse.
  AffineMap fixed_to_model;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
      fixed_to_model.matrix[i][j] = transform->GetMatrix()(i, j);
    fixed_to_model.offset[i] = transform->GetOffset()[i];
  }
  result.map = fixed_to_model.inverse();
  return result;
}
} // namespace heart
