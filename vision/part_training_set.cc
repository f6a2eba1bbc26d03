#include "vision/part_training_set.h"

#include <algorithm>

#include "vision/body_part_labels.h"

namespace vt::vision {

PartTrainingImage LabelledFrame(const DepthImage& depth, const IdealDepth& ideal,
                                const std::vector<uint8_t>& rig_limbs, const KinectFrame& truth,
                                const SegmentationOptions& segmentation) {
  PartTrainingImage out;
  out.depth = depth;
  const std::vector<uint8_t> parts = BodyPartLabels(ideal, rig_limbs, truth);
  const PersonSegment person = SegmentPerson(depth, segmentation);
  out.labels.assign(depth.depth_mm.size(), kUnlabelledPixel);
  for (size_t i = 0; i < out.labels.size(); ++i) {
    if (depth.depth_mm[i] == 0) continue;
    const bool segmented = person.found && person.mask[i] != 0;
    if (segmented || ideal.label[i] == SurfaceLabel::kPerson) out.labels[i] = parts[i];
  }
  // And every other reading in the range a person is looked for (the walls, the floor, what
  // stands in the room), as whatever it is: the tracker asks the classifier which region holds
  // the person, so it must know a wall when it sees one.
  const int max_mm = static_cast<int>(kPartSearchMaxDepthM * 1000.0);
  const int min_mm = static_cast<int>(segmentation.min_depth_m * 1000.0);
  for (size_t i = 0; i < out.labels.size(); ++i) {
    const int mm = depth.depth_mm[i];
    if (out.labels[i] == kUnlabelledPixel && mm >= min_mm && mm <= max_mm) {
      out.labels[i] = parts[i];
    }
  }
  return out;
}

PartTrainingImage Mirrored(const PartTrainingImage& image) {
  PartTrainingImage out = image;
  const int w = image.depth.width();
  for (int v = 0; v < image.depth.height(); ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t from = static_cast<size_t>(v) * w + u;
      const size_t to = static_cast<size_t>(v) * w + (w - 1 - u);
      out.depth.depth_mm[to] = image.depth.depth_mm[from];
      const uint8_t label = image.labels[from];
      out.labels[to] = label == kUnlabelledPixel ? label : MirroredBodyPart(label);
    }
  }
  return out;
}

int AppendPartTrainingImages(DepthWorld* world, const PartTrainingOptions& options,
                             std::vector<PartTrainingImage>* out) {
  const std::vector<uint8_t> rig_limbs = RigLimbParts(world->body());
  const int step = options.frame_step < 1 ? 1 : options.frame_step;
  int appended = 0;
  const int frames = options.max_frames > 0 ? std::min(options.max_frames, world->frame_count())
                                            : world->frame_count();
  for (int f = 0; f < frames; ++f) {
    KinectFrame truth;
    // Every frame is rendered: the poser carries limb twist from frame to frame.
    const DepthImage depth = world->Render(f, &truth);
    if (f % step != 0) continue;
    PartTrainingImage image =
        LabelledFrame(depth, world->last_ideal(), rig_limbs, truth, options.segmentation);
    if (options.mirror) {
      out->push_back(Mirrored(image));
      ++appended;
    }
    out->push_back(std::move(image));
    ++appended;
  }
  return appended;
}

}  // namespace vt::vision
