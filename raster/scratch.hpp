// Memory a draw keeps between draws, one object per type: the vertex stage's outputs,
// the set-up chunks, a tessellated draw's point lists. A steady frame finds every
// object already sized by the last one and allocates nothing.
//
// One draw at a time: two draws that run at once need two of these (the frame graph
// gives each pass that may overlap another its own Pipeline, and so its own).
#pragma once

#include <map>
#include <memory>
#include <typeindex>

namespace ts {

class ScratchSlots {
public:
    // A copy starts empty: sharing the objects would let two draws use one.
    ScratchSlots() = default;
    ScratchSlots(const ScratchSlots&) {}
    ScratchSlots& operator=(const ScratchSlots&) {
        slots_.clear();
        return *this;
    }
    ScratchSlots(ScratchSlots&&) = default;
    ScratchSlots& operator=(ScratchSlots&&) = default;

    // The kept T, default-constructed on first use. Its address stays the same while
    // other types are added.
    template <class T> T& get() {
        auto& slot = slots_[std::type_index(typeid(T))];
        if (!slot) slot = std::make_shared<T>();
        return *static_cast<T*>(slot.get());
    }

private:
    std::map<std::type_index, std::shared_ptr<void>> slots_;
};

}  // namespace ts
