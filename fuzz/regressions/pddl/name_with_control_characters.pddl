(define (problem p) (:domain table-clearing)
; object o1 = a[2J
(:objects o1 - obj) (:init) (:goal (and (removed o1))))
