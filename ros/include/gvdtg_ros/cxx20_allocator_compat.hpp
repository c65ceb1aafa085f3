// SPDX-License-Identifier: BSD-3-Clause
// C++20 removed std::allocator<T>::rebind, which Debian's ROS 1 message headers (and
// ros/serialization.h) still use. ros/cmake/RosCxx20Compat.cmake copies those headers into the
// build tree with `ContainerAllocator::template rebind<` replaced by
// `::gvdtg_ros_compat::Rebind<ContainerAllocator>::template rebind<`, which goes through
// std::allocator_traits (what newer gencpp emits).
#pragma once

#include <memory>

namespace gvdtg_ros_compat {

template <class Alloc>
struct Rebind {
  template <class T>
  struct rebind {
    using other = typename std::allocator_traits<Alloc>::template rebind_alloc<T>;
  };
};

}  // namespace gvdtg_ros_compat
