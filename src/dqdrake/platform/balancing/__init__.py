"""Automatic mass balancing of the platform's upper stage: the least-squares estimate of the
centre of mass's offset from CR, the capture / release / correct procedure, and its scenario
kind (``kind: balancing``)."""
