simulation:
  duration: abc
