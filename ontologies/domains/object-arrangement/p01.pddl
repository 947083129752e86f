; "Put all the fruits in the bowl": an apple, a banana and an orange lie on
; the table next to an empty bowl; the carrot is not a fruit and stays put.
(define (problem object-arrangement-p01)
  (:domain object-arrangement)
  (:objects
    arm1 - arm
    apple1 - apple
    banana1 - banana
    orange1 - orange
    carrot1 - carrot
    bowl1 - bowl
    table-centre - table-area)
  (:init
    (handempty arm1)
    (on apple1 table-centre)
    (on banana1 table-centre)
    (on orange1 table-centre)
    (on carrot1 table-centre))
  (:goal (and
    (in apple1 bowl1)
    (in banana1 bowl1)
    (in orange1 bowl1))))
