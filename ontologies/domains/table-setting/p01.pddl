; Set the table for two: everything waits on the sideboard.
(define (problem table-setting-p01)
  (:domain table-setting)
  (:objects
    waiter - robot
    plate1 plate2 - plate
    fork1 fork2 - fork
    knife1 knife2 - knife
    glass1 glass2 - glass
    sideboard - storage
    seat-north seat-south - seat)
  (:init
    (hand-empty waiter)
    (stored plate1 sideboard) (stored plate2 sideboard)
    (stored fork1 sideboard) (stored fork2 sideboard)
    (stored knife1 sideboard) (stored knife2 sideboard)
    (stored glass1 sideboard) (stored glass2 sideboard)
    (no-plate seat-north) (no-plate seat-south))
  (:goal (and
    (setting-complete seat-north)
    (setting-complete seat-south))))
