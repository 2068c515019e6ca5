# proto/'s unit tests: the ZeroMQ transport and the wire conversions.
strider_add_test(transport_test LIBS strider_proto)
strider_add_test(convert_test LIBS strider_proto)
