// `tableclear calibrate` end to end (filled in below).
