GNU 12.2.0 Release native(-march=skylake-avx512 1cd709340dd3) sanitize=
