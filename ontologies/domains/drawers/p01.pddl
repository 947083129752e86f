; Put the scissors from the desk into the closed top drawer and close it again.
(define (problem drawers-p01)
  (:domain drawers)
  (:objects
    helper - robot
    scissors - item
    top-drawer - drawer
    desk - surface)
  (:init
    (hand-free helper)
    (is-closed top-drawer)
    (on-surface scissors desk))
  (:goal (and
    (inside scissors top-drawer)
    (is-closed top-drawer))))
