#include "vision/human_body.h"

// Debian's libtinygltf holds the implementation; the bodies carry no images, so the header is
// used without stb_image (assets/human/README.md).
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <utility>

namespace vt::vision {
namespace {

// The bytes of `accessor` as `count` elements of `components` values of C++ type T, after
// checking its component type and element type; an error says which attribute is wrong.
template <typename T>
Result<std::vector<T>> ReadAccessor(const tinygltf::Model& model, int index, int component_type,
                                    int type, int components, const std::string& path,
                                    const std::string& what) {
  auto fail = [&](const std::string& why) { return Error{path, 0, what + ": " + why}; };
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) return fail("missing");
  const tinygltf::Accessor& accessor = model.accessors[static_cast<size_t>(index)];
  if (accessor.componentType != component_type || accessor.type != type) {
    return fail("of component type " + std::to_string(accessor.componentType) + " and type " +
                std::to_string(accessor.type) + ", expected " + std::to_string(component_type) +
                " and " + std::to_string(type));
  }
  if (accessor.bufferView < 0 ||
      accessor.bufferView >= static_cast<int>(model.bufferViews.size())) {
    return fail("has no buffer view");
  }
  const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(accessor.bufferView)];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) {
    return fail("has no buffer");
  }
  const std::vector<unsigned char>& data = model.buffers[static_cast<size_t>(view.buffer)].data;
  const size_t element = sizeof(T) * static_cast<size_t>(components);
  const size_t stride = view.byteStride != 0 ? view.byteStride : element;
  const size_t start = view.byteOffset + accessor.byteOffset;
  const size_t count = accessor.count;
  if (count == 0) return std::vector<T>();
  if (stride < element || start > data.size() || view.byteOffset + view.byteLength > data.size() ||
      (count - 1) * stride + element > view.byteLength - accessor.byteOffset) {
    return fail("runs past its buffer");
  }
  std::vector<T> out(count * static_cast<size_t>(components));
  for (size_t i = 0; i < count; ++i) {
    std::memcpy(&out[i * static_cast<size_t>(components)], data.data() + start + i * stride,
                element);
  }
  return out;
}

Result<std::vector<Eigen::Vector3f>> ReadVec3(const tinygltf::Model& model, int index,
                                              const std::string& path, const std::string& what) {
  auto values = ReadAccessor<float>(model, index, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                    3, path, what);
  if (!values) return values.error();
  std::vector<Eigen::Vector3f> out(values->size() / 3);
  for (size_t i = 0; i < out.size(); ++i) {
    out[i] = Eigen::Vector3f((*values)[3 * i], (*values)[3 * i + 1], (*values)[3 * i + 2]);
  }
  return out;
}

Eigen::Vector3d Vec3FromJson(const tinygltf::Value& value) {
  Eigen::Vector3d out = Eigen::Vector3d::Constant(std::nan(""));
  if (!value.IsArray() || value.ArrayLen() != 3) return out;
  for (int k = 0; k < 3; ++k) {
    const tinygltf::Value& v = value.Get(k);
    if (v.IsNumber()) out[k] = v.GetNumberAsDouble();
  }
  return out;
}

// The skin's joints in the file's order, with parents from the node tree and bind positions from
// each joint node's extras.head and extras.tail.
Status ReadJoints(const tinygltf::Model& model, const tinygltf::Skin& skin, const std::string& path,
                  HumanBody* body) {
  std::map<int, int> joint_of_node;
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const int node = skin.joints[j];
    if (node < 0 || node >= static_cast<int>(model.nodes.size())) {
      return Error{path, 0, "skin joint " + std::to_string(j) + " is not a node"};
    }
    joint_of_node[node] = static_cast<int>(j);
  }
  body->joints.resize(skin.joints.size());
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const tinygltf::Node& node = model.nodes[static_cast<size_t>(skin.joints[j])];
    body->joints[j].name = node.name;
    body->joints[j].head = Vec3FromJson(node.extras.Get("head"));
    body->joints[j].tail = Vec3FromJson(node.extras.Get("tail"));
    if (!body->joints[j].head.allFinite() || !body->joints[j].tail.allFinite()) {
      return Error{path, 0, "joint " + node.name + " has no extras.head and extras.tail"};
    }
    for (int child : node.children) {
      auto found = joint_of_node.find(child);
      if (found == joint_of_node.end()) continue;
      if (found->second <= static_cast<int>(j)) {
        return Error{path, 0,
                     "joint " + model.nodes[static_cast<size_t>(child)].name +
                         " is listed before its parent " + node.name};
      }
      body->joints[static_cast<size_t>(found->second)].parent = static_cast<int>(j);
    }
  }
  return {};
}

Status ReadSkin(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                const std::string& path, HumanBody* body) {
  auto attribute = [&](const char* name) {
    auto found = primitive.attributes.find(name);
    return found == primitive.attributes.end() ? -1 : found->second;
  };
  auto positions = ReadVec3(model, attribute("POSITION"), path, "POSITION");
  if (!positions) return positions.error();
  auto normals = ReadVec3(model, attribute("NORMAL"), path, "NORMAL");
  if (!normals) return normals.error();
  auto joints =
      ReadAccessor<uint8_t>(model, attribute("JOINTS_0"), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                            TINYGLTF_TYPE_VEC4, 4, path, "JOINTS_0");
  if (!joints) return joints.error();
  auto weights = ReadAccessor<float>(model, attribute("WEIGHTS_0"), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                     TINYGLTF_TYPE_VEC4, 4, path, "WEIGHTS_0");
  if (!weights) return weights.error();
  auto indices =
      ReadAccessor<uint16_t>(model, primitive.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                             TINYGLTF_TYPE_SCALAR, 1, path, "indices");
  if (!indices) return indices.error();
  const size_t n = positions->size();
  if (normals->size() != n || joints->size() != 4 * n || weights->size() != 4 * n) {
    return Error{path, 0, "the body's attributes have different vertex counts"};
  }
  if (indices->size() % 3 != 0) return Error{path, 0, "indices are not whole triangles"};
  body->positions = std::move(*positions);
  body->normals = std::move(*normals);
  body->influence_joints.resize(n);
  body->influence_weights.resize(n);
  for (size_t v = 0; v < n; ++v) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      const uint8_t joint = (*joints)[4 * v + static_cast<size_t>(k)];
      const float weight = (*weights)[4 * v + static_cast<size_t>(k)];
      if (weight > 0 && joint >= body->joints.size()) {
        return Error{path, 0,
                     "vertex " + std::to_string(v) + " names joint " + std::to_string(joint) +
                         " of " + std::to_string(body->joints.size())};
      }
      if (!(weight >= 0)) return Error{path, 0, "vertex " + std::to_string(v) + ": a weight < 0"};
      body->influence_joints[v][static_cast<size_t>(k)] = joint;
      body->influence_weights[v][k] = weight;
      sum += weight;
    }
    if (std::abs(sum - 1.0) > 1e-3) {
      return Error{
          path, 0,
          "vertex " + std::to_string(v) + ": weights sum to " + std::to_string(sum) + ", not 1"};
    }
  }
  body->triangles.resize(indices->size());
  for (size_t i = 0; i < indices->size(); ++i) {
    if ((*indices)[i] >= n) return Error{path, 0, "a triangle names a vertex past the last"};
    body->triangles[i] = (*indices)[i];
  }
  return {};
}

}  // namespace

int HumanBody::JointIndex(const std::string& joint_name) const {
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == joint_name) return static_cast<int>(j);
  }
  return -1;
}

namespace {

// The body of a model tinygltf read from `path`.
Result<HumanBody> BodyFromModel(const tinygltf::Model& model, const std::string& path) {
  // The first node with both a mesh and a skin is the body.
  const tinygltf::Node* body_node = nullptr;
  for (const tinygltf::Node& node : model.nodes) {
    if (node.mesh >= 0 && node.skin >= 0) {
      body_node = &node;
      break;
    }
  }
  if (body_node == nullptr || body_node->mesh >= static_cast<int>(model.meshes.size()) ||
      body_node->skin >= static_cast<int>(model.skins.size())) {
    return Error{path, 0, "no skinned mesh"};
  }
  const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(body_node->mesh)];
  if (mesh.primitives.empty()) return Error{path, 0, "the body's mesh has no primitive"};
  const tinygltf::Skin& skin = model.skins[static_cast<size_t>(body_node->skin)];
  if (skin.joints.empty() || skin.joints.size() > 256) {
    return Error{
        path, 0,
        "the skin has " + std::to_string(skin.joints.size()) + " joints (1 to 256 expected)"};
  }
  HumanBody body;
  body.name = body_node->name;
  if (auto joints = ReadJoints(model, skin, path, &body); !joints) return joints.error();
  if (auto vertices = ReadSkin(model, mesh.primitives[0], path, &body); !vertices) {
    return vertices.error();
  }
  if (!model.scenes.empty()) {
    const tinygltf::Value& kinect = model.scenes[0].extras.Get("kinect_v2_bind_positions_m");
    if (kinect.IsObject()) {
      for (const std::string& key : kinect.Keys()) {
        const Eigen::Vector3d p = Vec3FromJson(kinect.Get(key));
        if (p.allFinite()) body.kinect_bind_positions[key] = p;
      }
    }
  }
  return body;
}

// tinygltf's message without the line breaks it ends with.
std::string Trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return text;
}

}  // namespace

Result<HumanBody> LoadHumanBody(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Error{path, 0, "no such file"};
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  const bool binary = path.size() >= 4 && path.compare(path.size() - 4, 4, ".glb") == 0;
  const bool loaded = binary ? loader.LoadBinaryFromFile(&model, &error, &warning, path)
                             : loader.LoadASCIIFromFile(&model, &error, &warning, path);
  if (!loaded) return Error{path, 0, "not a readable glTF file: " + Trimmed(error)};
  return BodyFromModel(model, path);
}

Result<HumanBody> ParseHumanBodyGlb(std::span<const uint8_t> bytes, const std::string& name) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  if (bytes.size() > (1u << 30)) return Error{name, 0, "larger than 1 GiB"};
  if (!loader.LoadBinaryFromMemory(&model, &error, &warning, bytes.data(),
                                   static_cast<unsigned int>(bytes.size()), "")) {
    return Error{name, 0, "not a readable glTF file: " + Trimmed(error)};
  }
  return BodyFromModel(model, name);
}

std::vector<Eigen::Affine3f> SkinningTransforms(const HumanBody& body,
                                                std::span<const Eigen::Quaternionf> local_rotations,
                                                const Eigen::Vector3f& root_translation) {
  const size_t n = body.joints.size();
  std::vector<Eigen::Affine3f> world(n), skinning(n);
  for (size_t j = 0; j < n; ++j) {
    const BodyJoint& joint = body.joints[j];
    const Eigen::Vector3f head = joint.head.cast<float>();
    const Eigen::Quaternionf rotation =
        j < local_rotations.size() ? local_rotations[j] : Eigen::Quaternionf::Identity();
    // Posed world transform: the parent's, then the bone's offset from the parent's head in the
    // bind pose (bind orientations are identity), then the joint's own rotation.
    Eigen::Affine3f local = Eigen::Affine3f::Identity();
    if (joint.parent < 0) {
      local.translate(head + root_translation);
    } else {
      local.translate(head - body.joints[static_cast<size_t>(joint.parent)].head.cast<float>());
    }
    local.rotate(rotation);
    world[j] = joint.parent < 0 ? local : world[static_cast<size_t>(joint.parent)] * local;
    // The inverse bind transform is a translation by -head.
    skinning[j] = world[j] * Eigen::Translation3f(-head);
  }
  return skinning;
}

Eigen::Vector3f SkinVertex(const HumanBody& body, std::span<const Eigen::Affine3f> skinning,
                           size_t v) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int k = 0; k < 4; ++k) {
    const float weight = body.influence_weights[v][k];
    if (weight == 0) continue;
    const size_t joint = body.influence_joints[v][static_cast<size_t>(k)];
    if (joint >= skinning.size()) continue;
    sum += weight * (skinning[joint] * body.positions[v]);
  }
  return sum;
}

void SkinVertices(const HumanBody& body, std::span<const Eigen::Affine3f> skinning,
                  std::vector<Eigen::Vector3f>* out) {
  out->resize(body.positions.size());
  for (size_t v = 0; v < body.positions.size(); ++v) (*out)[v] = SkinVertex(body, skinning, v);
}

double AlongBone(const BodyJoint& joint, const Eigen::Vector3d& point) {
  const Eigen::Vector3d axis = joint.tail - joint.head;
  const double length2 = axis.squaredNorm();
  if (length2 < 1e-12) return 0;
  return std::clamp((point - joint.head).dot(axis) / length2, 0.0, 1.0);
}

}  // namespace vt::vision
