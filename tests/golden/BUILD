GNU 12 -march=x86-64-v3 -ffp-contract=off
