; Three disks (d1 smallest) stacked on the left peg; move the tower to the right peg.
(define (problem hanoi-p01)
  (:domain hanoi)
  (:objects
    peg-left peg-middle peg-right - peg
    d1 d2 d3 - disk)
  (:init
    (smaller d2 d1)
    (smaller d3 d1)
    (smaller peg-left d1)
    (smaller peg-middle d1)
    (smaller peg-right d1)
    (smaller d3 d2)
    (smaller peg-left d2)
    (smaller peg-middle d2)
    (smaller peg-right d2)
    (smaller peg-left d3)
    (smaller peg-middle d3)
    (smaller peg-right d3)
    (on d3 peg-left)
    (on d1 d2)
    (on d2 d3)
    (clear d1)
    (clear peg-middle)
    (clear peg-right))
  (:goal (and
    (on d3 peg-right)
    (on d1 d2)
    (on d2 d3))))
