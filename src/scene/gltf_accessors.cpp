// GltfLoader's accessors (scene/gltf_loader.h): buffer views and accessors read only after
// every offset, stride and count has been checked against what holds it.
#include "scene/gltf_loader.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace voltex {
namespace {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and are read with memcpy");

bool isIndexComponent(int componentType) {
    return componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

}  // namespace

float readComponentAsFloat(const uint8_t* p, int componentType, bool normalized) {
    // glTF 2.0 section 3.11: normalised signed values map with max(c / MAX, -1).
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? float(*p) / 255.0f : float(*p);
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            float v = float(int8_t(*p));
            return normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? float(v) / 65535.0f : float(v);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return float(v);
        }
        case TINYGLTF_COMPONENT_TYPE_INT: {
            int32_t v;
            std::memcpy(&v, p, 4);
            return float(v);
        }
        default:
            return 0.0f;  // rejected before any read
    }
}

uint32_t readComponentAsIndex(const uint8_t* p, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return *p;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
        default:
            return 0;  // rejected before any read
    }
}


const tinygltf::BufferView& GltfLoader::bufferView(int index, const std::string& user) const {
    if (index < 0 || size_t(index) >= model_.bufferViews.size()) {
        throw error(user + " refers to missing buffer view " + std::to_string(index));
    }
    return model_.bufferViews[size_t(index)];
}

const uint8_t* GltfLoader::viewData(int viewIndex, size_t offset, size_t stride, size_t count,
                                    size_t elementSize, const std::string& user) const {
    const tinygltf::BufferView& view = bufferView(viewIndex, user);
    const std::string viewName = "buffer view " + std::to_string(viewIndex);
    if (view.buffer < 0 || size_t(view.buffer) >= model_.buffers.size()) {
        throw error(viewName + " refers to missing buffer " + std::to_string(view.buffer));
    }
    const tinygltf::Buffer& buffer = model_.buffers[size_t(view.buffer)];
    if (view.byteOffset > buffer.data.size() ||
        view.byteLength > buffer.data.size() - view.byteOffset) {
        throw error(viewName + " reads past the end of buffer " + std::to_string(view.buffer));
    }
    if (count > 0) {
        // count <= 2^31 and stride, elementSize <= 2^16: no overflow in 64 bits.
        uint64_t span = uint64_t(count - 1) * stride + elementSize;
        if (offset > view.byteLength || span > view.byteLength - offset) {
            throw error(user + " reads past the end of " + viewName);
        }
    }
    return buffer.data.data() + view.byteOffset + offset;
}

size_t GltfLoader::accessorCount(int index, size_t maxElements, const std::string& user,
                                 const std::string& limit) const {
    if (index < 0 || size_t(index) >= model_.accessors.size()) {
        throw error(user + " refers to missing accessor " + std::to_string(index));
    }
    const size_t count = model_.accessors[size_t(index)].count;
    if (count > maxElements) {
        throw error("accessor " + std::to_string(index) + " (" + user + ") has " +
                    std::to_string(count) + " elements, above " + limit);
    }
    return count;
}

template <typename T>
std::vector<T> GltfLoader::readAccessor(int index, int components, const std::string& user,
                                        bool indexComponents, ComponentReader<T> convert) const {
    if (index < 0 || size_t(index) >= model_.accessors.size()) {
        throw error(user + " refers to missing accessor " + std::to_string(index));
    }
    const tinygltf::Accessor& acc = model_.accessors[size_t(index)];
    const std::string name = "accessor " + std::to_string(index);
    if (tinygltf::GetNumComponentsInType(uint32_t(acc.type)) != components) {
        throw error(name + " (" + user + ") has " +
                    std::to_string(tinygltf::GetNumComponentsInType(uint32_t(acc.type))) +
                    " components per element, expected " + std::to_string(components));
    }
    int componentSize = tinygltf::GetComponentSizeInBytes(uint32_t(acc.componentType));
    bool typeOk = indexComponents ? isIndexComponent(acc.componentType)
                                  : componentSize > 0 && componentSize <= 4;
    if (!typeOk) {
        throw error(name + " (" + user + ") has unsupported component type " +
                    std::to_string(acc.componentType));
    }
    if (acc.count > kMaxAccessorElements) {
        throw error(name + " has an implausible element count " + std::to_string(acc.count));
    }
    const size_t elementSize = size_t(componentSize) * size_t(components);

    // Every view is checked against its buffer before `out` is allocated: the count is
    // the file's claim, and only a view that holds it makes the allocation legitimate.
    const uint8_t* base = nullptr;
    size_t stride = elementSize;
    if (acc.bufferView >= 0) {
        stride = bufferView(acc.bufferView, name).byteStride;
        if (stride == 0) stride = elementSize;
        if (stride < elementSize) {
            throw error(name + " has byteStride " + std::to_string(stride) +
                        ", less than its " + std::to_string(elementSize) + "-byte elements");
        }
        base = viewData(acc.bufferView, acc.byteOffset, stride, acc.count, elementSize, name);
    }
    const uint8_t* sparseIndices = nullptr;
    const uint8_t* sparseValues = nullptr;
    size_t sparseCount = 0, sparseIndexSize = 0;
    if (acc.sparse.isSparse) {
        const auto& sparse = acc.sparse;
        if (sparse.count < 0 || size_t(sparse.count) > acc.count ||
            sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
            throw error(name + " has an invalid sparse section");
        }
        if (!isIndexComponent(sparse.indices.componentType)) {
            throw error(name + " has sparse indices of unsupported component type " +
                        std::to_string(sparse.indices.componentType));
        }
        sparseCount = size_t(sparse.count);
        sparseIndexSize =
            size_t(tinygltf::GetComponentSizeInBytes(uint32_t(sparse.indices.componentType)));
        sparseIndices = viewData(sparse.indices.bufferView, size_t(sparse.indices.byteOffset),
                                 sparseIndexSize, sparseCount, sparseIndexSize,
                                 name + " sparse indices");
        sparseValues = viewData(sparse.values.bufferView, size_t(sparse.values.byteOffset),
                                elementSize, sparseCount, elementSize, name + " sparse values");
    }

    // Without a buffer view the accessor is all zeros (plus its sparse values); its count
    // was bounded by the caller's budget.
    std::vector<T> out(acc.count * size_t(components), T{});
    if (base) {
        for (size_t i = 0; i < acc.count; ++i) {
            const uint8_t* element = base + i * stride;
            for (int c = 0; c < components; ++c) {
                out[i * size_t(components) + size_t(c)] =
                    convert(element + size_t(c) * size_t(componentSize), acc.componentType,
                            acc.normalized);
            }
        }
    }

    for (size_t k = 0; k < sparseCount; ++k) {
        uint32_t target = readComponentAsIndex(sparseIndices + k * sparseIndexSize,
                                               acc.sparse.indices.componentType);
        if (target >= acc.count) {
            throw error(name + " has sparse index " + std::to_string(target) +
                        " out of range (" + std::to_string(acc.count) + " elements)");
        }
        for (int c = 0; c < components; ++c) {
            out[size_t(target) * size_t(components) + size_t(c)] =
                convert(sparseValues + k * elementSize + size_t(c) * size_t(componentSize),
                        acc.componentType, acc.normalized);
        }
    }
    return out;
}

std::vector<float> GltfLoader::readFloats(int index, int components, const std::string& user) const {
    return readAccessor<float>(index, components, user, false, &readComponentAsFloat);
}

std::vector<uint32_t> GltfLoader::readIndices(int index, const std::string& user) const {
    return readAccessor<uint32_t>(index, 1, user, true, [](const uint8_t* p, int type, bool) {
        return readComponentAsIndex(p, type);
    });
}

template std::vector<float> GltfLoader::readAccessor<float>(int, int, const std::string&, bool,
                                                            ComponentReader<float>) const;
template std::vector<uint32_t> GltfLoader::readAccessor<uint32_t>(int, int, const std::string&, bool,
                                                                  ComponentReader<uint32_t>) const;

}  // namespace voltex
