// Vector-space operations on a state value, as the integrators need them (rk4.hpp), without
// allocation. A state is a struct whose one data member `x` is a fixed-size Eigen vector
// (ClosedLoopState, ControllerState); it opts in by specializing is_state. The operations are
// lazy: a sum or a scaled state is an Eigen expression over the vectors, evaluated in one pass
// when it is assigned, so RK4's `x + h/2 k1` and `x + h/6 (k1 + 2 k2 + 2 k3 + k4)` build no
// temporary states.
#pragma once

#include <utility>

namespace rovsmc {

/// True for the state types that take part in the arithmetic below.
template <class T>
inline constexpr bool is_state = false;

namespace detail {
/// dst = src, or dst += src, for a fixed-size vector and an expression of its size: the
/// leading multiple of four elements as one block and the rest apart. Eigen evaluates a block
/// of 4k doubles with 4-wide packets, where for the closed loop's 33 it takes 2-wide ones; each
/// element gets the same operations either way.
template <class Dst, class Src>
[[gnu::always_inline]] inline void assign_by_packets(Dst& dst, const Src& src) {
  constexpr int n = Dst::SizeAtCompileTime;
  constexpr int body = n / 4 * 4;
  if constexpr (body == n) {
    dst = src;
  } else {
    dst.template head<body>() = src.template head<body>();
    dst.template tail<n - body>() = src.template tail<n - body>();
  }
}
template <class Dst, class Src>
[[gnu::always_inline]] inline void add_by_packets(Dst& dst, const Src& src) {
  constexpr int n = Dst::SizeAtCompileTime;
  constexpr int body = n / 4 * 4;
  if constexpr (body == n) {
    dst += src;
  } else {
    dst.template head<body>() += src.template head<body>();
    dst.template tail<n - body>() += src.template tail<n - body>();
  }
}
}  // namespace detail

/// A linear combination of states not yet evaluated; converts to (and assigns to) a state.
template <class Expression>
struct StateExpression {
  Expression vector;
  template <class State>
  requires is_state<State>
  operator State() const {  // implicit: it stands for a state
    State s;
    detail::assign_by_packets(s.x, vector);
    return s;
  }
};

namespace detail {
template <class E>
StateExpression<E> state_expression(E&& e) {
  return {std::forward<E>(e)};
}
template <class State>
requires is_state<State>
const auto& vector_of(const State& s) {
  return s.x;
}
template <class E>
const E& vector_of(const StateExpression<E>& s) {
  return s.vector;
}
template <class T>
inline constexpr bool is_state_operand = is_state<T>;
template <class E>
inline constexpr bool is_state_operand<StateExpression<E>> = true;
}  // namespace detail

template <class A, class B>
requires detail::is_state_operand<A> && detail::is_state_operand<B>
auto operator+(const A& a, const B& b) {
  return detail::state_expression(detail::vector_of(a) + detail::vector_of(b));
}
template <class A>
requires detail::is_state_operand<A>
auto operator*(double h, const A& a) {
  return detail::state_expression(h * detail::vector_of(a));
}
template <class State, class A>
requires is_state<State> && detail::is_state_operand<A> State& operator+=(State& a, const A& b) {
  detail::add_by_packets(a.x, detail::vector_of(b));
  return a;
}

}  // namespace rovsmc
