#pragma once
// An examination written as a scanner writes it: one DICOM series per slice
// (MR Image Storage, one file per phase, unsigned 16-bit pixels), the slices
// of one study sharing a frame of reference; ImagePositionPatient,
// ImageOrientationPatient, PixelSpacing, SliceThickness and TriggerTime say
// where and when each image is.
#include "imaging/cine_examination.h"

namespace heart
{
/// Writes `exam` under `folder` (created): `<label>_sax_NN/phase_PPP.dcm`
/// and `<label>_lax_NN/phase_PPP.dcm`. Intensities are rounded, negative ones
/// set to 0; one above 65535 (or not a number) is a ComputationError rather
/// than clipped.
void write_dicom(const CineExamination& exam, const std::filesystem::path& folder,
                 const std::string& label);
} // namespace heart
