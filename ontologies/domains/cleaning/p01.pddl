; Tidy the kitchen counter: wipe it and bin the two wrappers lying there.
(define (problem cleaning-p01)
  (:domain cleaning)
  (:objects
    cleaner - robot
    kitchen - area
    counter1 - countertop
    wrapper1 wrapper2 - wrapper
    kitchen-bin - waste-bin)
  (:init
    (robot-at cleaner kitchen)
    (gripper-free cleaner)
    (surface-in counter1 kitchen)
    (dirty counter1)
    (litter-at wrapper1 kitchen)
    (litter-at wrapper2 kitchen)
    (bin-in kitchen-bin kitchen)
    (bin-empty kitchen-bin))
  (:goal (and
    (clean counter1)
    (in-bin wrapper1 kitchen-bin)
    (in-bin wrapper2 kitchen-bin))))
