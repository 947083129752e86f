; Three rooms: wipe the dining table, the office desk and the kitchen
; counter, pick up the litter everywhere, and leave the only waste bin (in
; the kitchen, already half full) emptied with everything disposed of.
(define (problem cleaning-p02)
  (:domain cleaning)
  (:objects
    cleaner - robot
    kitchen dining-room office - area
    counter1 - countertop
    dining-table - tabletop
    desk1 - desk
    wrapper1 - wrapper
    scrap1 scrap2 - paper-scrap
    can1 old-can - drink-can
    kitchen-bin - waste-bin)
  (:init
    (robot-at cleaner office)
    (gripper-free cleaner)
    (surface-in counter1 kitchen)
    (surface-in dining-table dining-room)
    (surface-in desk1 office)
    (dirty counter1) (dirty dining-table) (dirty desk1)
    (litter-at wrapper1 dining-room)
    (litter-at scrap1 office)
    (litter-at scrap2 office)
    (litter-at can1 dining-room)
    (bin-in kitchen-bin kitchen)
    (in-bin old-can kitchen-bin))
  (:goal (and
    (clean counter1) (clean dining-table) (clean desk1)
    (disposed wrapper1) (disposed scrap1) (disposed scrap2)
    (disposed can1) (disposed old-can)
    (bin-empty kitchen-bin))))
