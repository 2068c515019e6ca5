// placeholder, replaced by the parity checker
