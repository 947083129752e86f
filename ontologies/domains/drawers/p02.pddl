; Swap things around: batteries come out of the kitchen drawer onto the
; counter, the mug moves from the wall cabinet to the counter, the tape and
; the spice jar go away, and every unit ends up closed.
(define (problem drawers-p02)
  (:domain drawers)
  (:objects
    helper - robot
    batteries mug tape spice-jar keys - item
    kitchen-drawer desk-drawer - drawer
    wall-cabinet sink-cabinet - cabinet
    counter table - surface)
  (:init
    (hand-free helper)
    (is-closed kitchen-drawer)
    (is-open desk-drawer)
    (is-closed wall-cabinet)
    (is-open sink-cabinet)
    (inside batteries kitchen-drawer)
    (inside keys kitchen-drawer)
    (inside mug wall-cabinet)
    (on-surface tape table)
    (on-surface spice-jar counter))
  (:goal (and
    (on-surface batteries counter)
    (on-surface mug counter)
    (inside tape desk-drawer)
    (inside spice-jar sink-cabinet)
    (inside keys kitchen-drawer)
    (is-closed kitchen-drawer)
    (is-closed desk-drawer)
    (is-closed wall-cabinet)
    (is-closed sink-cabinet))))
