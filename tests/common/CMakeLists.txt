# common/'s unit tests: the training maths (networks, noise, ranks,
# optimisers, the normaliser, actor-critics) and the policy runner on real
# walker episodes.
foreach(name detmath_test noise_test philox_lanes_test mlp_test lstm_policy_test conv_stack_test
             conv_net_test obs_history_test ranks_test adam_test normalizer_test obs_transform_test
             es_test actor_critic_test recurrent_actor_critic_test advantages_test
             return_stats_test)
  strider_add_test(${name} LIBS strider_common)
endforeach()
strider_add_test(policy_runner_test LIBS strider_coordinator strider_worker)
# The mixture, its gate's fit and `strider mix`'s builder (app/mixture_builder.h).
strider_add_test(mixture_policy_test LIBS strider_app)
strider_add_test(mixture_actor_critic_test LIBS strider_checkpoint_policy)
