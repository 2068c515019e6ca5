# parity/'s unit tests: the checker on the reference's golden files.
strider_add_test(parity_test)
